//! Headless device setup. The adapter is chosen by `GLINT_ADAPTER`:
//! `software` (a CPU adapter such as Mesa's lavapipe), `hardware` (a real
//! GPU), or any other value as a case-insensitive part of the adapter's
//! name. Unset, glint prefers hardware and falls back to software.

use std::sync::{Arc, Mutex};

use wgpu::{Adapter, Device, DeviceType, Queue};

#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    #[error(
        "no GPU adapter matches GLINT_ADAPTER={wanted}; found: {found}. For a software adapter install Mesa's lavapipe (Debian/Ubuntu: apt-get install mesa-vulkan-drivers), or unset GLINT_ADAPTER"
    )]
    NoAdapter { wanted: String, found: String },
    #[error("cannot create a device on adapter '{adapter}': {message}")]
    Device { adapter: String, message: String },
    #[error(
        "GPU buffer '{buffer}' needs {size} bytes, over this adapter's limit of {limit} bytes per storage binding ({adapter}); render fewer pixels or a smaller scene"
    )]
    BufferTooLarge {
        buffer: &'static str,
        size: u64,
        limit: u64,
        adapter: String,
    },
    #[error(
        "the GPU device on '{adapter}' was lost ({reason}): rendering stopped; restart glint (a driver reset or a removed GPU causes this), or use `--backend cpu`"
    )]
    DeviceLost { adapter: String, reason: String },
    #[error("GPU error: {0}")]
    Wgpu(String),
}

/// A device and queue, and the adapter they came from. Cheap to clone (wgpu
/// handles are reference-counted), so a renderer owns one; an application
/// that already has a device (eframe) builds one with [`GpuContext::from_parts`].
#[derive(Clone, Debug)]
pub struct GpuContext {
    pub adapter: Adapter,
    pub device: Device,
    pub queue: Queue,
    pub adapter_name: String,
    /// Set by wgpu's device-lost callback: why the device is gone.
    lost: Arc<Mutex<Option<String>>>,
    /// A cap on the bytes of one of the triangles' bindings, below the
    /// adapter's limit ([`GpuContext::with_triangle_binding_limit`]).
    triangle_binding_cap: Option<u64>,
    /// The same for the texels' bindings ([`GpuContext::with_texel_binding_limit`]).
    texel_binding_cap: Option<u64>,
}

/// What `GLINT_ADAPTER` asks for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum AdapterChoice {
    Software,
    Hardware,
    Name(String),
    /// Hardware if there is one, else software.
    Any,
}

impl AdapterChoice {
    pub fn parse(s: &str) -> Self {
        match s.trim().to_ascii_lowercase().as_str() {
            "" | "any" => AdapterChoice::Any,
            "software" | "cpu" => AdapterChoice::Software,
            "hardware" | "gpu" => AdapterChoice::Hardware,
            _ => AdapterChoice::Name(s.trim().to_string()),
        }
    }

    /// `GLINT_ADAPTER` if set, else `default`.
    pub fn from_env(default: AdapterChoice) -> Self {
        match std::env::var("GLINT_ADAPTER") {
            Ok(v) => Self::parse(&v),
            Err(_) => default,
        }
    }

    fn label(&self) -> String {
        match self {
            AdapterChoice::Software => "software".into(),
            AdapterChoice::Hardware => "hardware".into(),
            AdapterChoice::Name(n) => n.clone(),
            AdapterChoice::Any => "any".into(),
        }
    }
}

fn is_software(a: &Adapter) -> bool {
    a.get_info().device_type == DeviceType::Cpu
}

impl GpuContext {
    /// Opens the adapter `choice` selects, requesting its full limits (the
    /// default limits are WebGL2-level and allow no compute).
    pub fn new(choice: &AdapterChoice) -> Result<Self, GpuError> {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapters = pollster::block_on(instance.enumerate_adapters(wgpu::Backends::all()));
        let compute: Vec<Adapter> = adapters
            .into_iter()
            .filter(|a| {
                a.get_downlevel_capabilities()
                    .flags
                    .contains(wgpu::DownlevelFlags::COMPUTE_SHADERS)
            })
            .collect();
        let found = if compute.is_empty() {
            "none".to_string()
        } else {
            compute
                .iter()
                .map(|a| format!("'{}' ({:?})", a.get_info().name, a.get_info().device_type))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let pick = |f: &dyn Fn(&Adapter) -> bool| compute.iter().position(f);
        let index = match choice {
            AdapterChoice::Software => pick(&is_software),
            AdapterChoice::Hardware => pick(&|a| !is_software(a)),
            AdapterChoice::Name(n) => {
                let n = n.to_ascii_lowercase();
                pick(&|a| a.get_info().name.to_ascii_lowercase().contains(&n))
            }
            AdapterChoice::Any => pick(&|a| !is_software(a)).or_else(|| pick(&is_software)),
        };
        let Some(index) = index else {
            return Err(GpuError::NoAdapter {
                wanted: choice.label(),
                found,
            });
        };
        let adapter = compute.into_iter().nth(index).expect("index from position");
        let adapter_name = adapter.get_info().name;
        let desc = wgpu::DeviceDescriptor {
            label: Some("glint"),
            required_limits: adapter.limits(),
            ..Default::default()
        };
        let (device, queue) =
            pollster::block_on(adapter.request_device(&desc)).map_err(|e| GpuError::Device {
                adapter: adapter_name.clone(),
                message: e.to_string(),
            })?;
        Ok(Self::from_parts(adapter, device, queue))
    }
}

impl GpuContext {
    /// Whether the adapter is a software one (a CPU adapter such as
    /// Mesa's lavapipe).
    pub fn is_software(&self) -> bool {
        is_software(&self.adapter)
    }

    /// Wraps a device created elsewhere; it must have compute-capable limits.
    /// Registers the device-lost callback that [`GpuContext::check_lost`]
    /// reports.
    pub fn from_parts(adapter: Adapter, device: Device, queue: Queue) -> Self {
        let adapter_name = adapter.get_info().name;
        let lost = Arc::new(Mutex::new(None));
        let flag = Arc::clone(&lost);
        device.set_device_lost_callback(move |reason, message| {
            if let Ok(mut l) = flag.lock() {
                *l = Some(format!("{reason:?}: {message}"));
            }
        });
        Self {
            adapter,
            device,
            queue,
            adapter_name,
            lost,
            triangle_binding_cap: None,
            texel_binding_cap: None,
        }
    }

    /// The largest storage binding the adapter allows, in bytes.
    pub fn binding_limit(&self) -> u64 {
        let limits = self.device.limits();
        limits
            .max_storage_buffer_binding_size
            .min(limits.max_buffer_size)
    }

    /// The bytes one of the triangles' bindings may hold: the adapter's
    /// limit, or the cap [`GpuContext::with_triangle_binding_limit`] set.
    pub fn triangle_binding_limit(&self) -> u64 {
        let limit = self.binding_limit();
        self.triangle_binding_cap.map_or(limit, |c| c.min(limit))
    }

    /// The bytes one of the texels' bindings may hold: the adapter's
    /// limit, or the cap [`GpuContext::with_texel_binding_limit`] set.
    pub fn texel_binding_limit(&self) -> u64 {
        let limit = self.binding_limit();
        self.texel_binding_cap.map_or(limit, |c| c.min(limit))
    }

    /// How many words of triangles (glint-core's `Geometry::gpu_words`) its
    /// triangle bindings hold together, for the loader to refuse a larger
    /// glTF scene before making it
    /// ([`glint_core::io::LoadOptions::triangle_capacity`]).
    pub fn triangle_capacity(&self) -> glint_core::io::TriangleCapacity {
        let per = crate::renderer::triangle_words_per_binding(self);
        glint_core::io::TriangleCapacity {
            // The kernel indexes the words with u32.
            words: (per * crate::bindings::TRIANGLE_BINDINGS as u64).min(u64::from(u32::MAX)),
            holder: format!(
                "the GPU adapter '{}' ({} storage bindings of {:.0} MiB)",
                self.adapter_name,
                crate::bindings::TRIANGLE_BINDINGS,
                (per * 16) as f64 / f64::from(1 << 20)
            ),
        }
    }

    /// The same context with the triangles' bindings held to `bytes`
    /// each: a small scene then spreads its triangles over several, as one
    /// over the adapter's limit does (the parity test of the split).
    pub fn with_triangle_binding_limit(mut self, bytes: u64) -> Self {
        self.triangle_binding_cap = Some(bytes);
        self
    }

    /// The same context with the texels' bindings held to `bytes` each,
    /// as [`GpuContext::with_triangle_binding_limit`] holds the triangles'.
    pub fn with_texel_binding_limit(mut self, bytes: u64) -> Self {
        self.texel_binding_cap = Some(bytes);
        self
    }

    /// The adapter's name and, where the driver gives one, its version
    /// ("llvmpipe (LLVM 15.0.6, 256 bits); Mesa 22.3.6 (LLVM 15.0.6)"): on
    /// lavapipe the version matters, Mesa 25.0 ran the path tracer 1.7×
    /// as fast as 22.3 (docs/performance.md).
    pub fn adapter_description(&self) -> String {
        let info = self.adapter.get_info();
        if info.driver_info.is_empty() {
            self.adapter_name.clone()
        } else {
            format!("{}; {}", self.adapter_name, info.driver_info)
        }
    }

    /// An error once the device is lost: callers stop issuing GPU work.
    pub fn check_lost(&self) -> Result<(), GpuError> {
        let reason = self.lost.lock().ok().and_then(|l| l.clone());
        match reason {
            Some(reason) => Err(GpuError::DeviceLost {
                adapter: self.adapter_name.clone(),
                reason,
            }),
            None => Ok(()),
        }
    }

    /// Maps a `MAP_READ` buffer after the submitted work completes and
    /// returns its bytes (the one readback path of glint-gpu).
    pub fn read_mapped(&self, staging: &wgpu::Buffer) -> Result<Vec<u8>, GpuError> {
        self.check_lost()?;
        let slice = staging.slice(..);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| GpuError::Wgpu(e.to_string()))?;
        rx.recv()
            .map_err(|e| GpuError::Wgpu(e.to_string()))?
            .map_err(|e| GpuError::Wgpu(e.to_string()))?;
        let view = slice
            .get_mapped_range()
            .map_err(|e| GpuError::Wgpu(e.to_string()))?;
        let out = view.to_vec();
        drop(view);
        staging.unmap();
        Ok(out)
    }
}
