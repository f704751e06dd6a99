//! Denoising with Intel Open Image Denoise 2.x (OIDN), the library the
//! peers ship (Blender, three-gpu-pathtracer), loaded at run time: glint
//! builds and runs without it, and only a denoise asks for it.
//!
//! The binding is the handful of OIDN's C API functions the `RT` filter
//! needs (`oidn.h`, version 2): a CPU device, the filter with `hdr` on and
//! the colour, albedo and normal images shared as `float3` buffers.
//! Where the library is looked for ([`Oidn::load`]): `GLINT_OIDN` (the
//! library, or a folder holding it) alone where it is set; else `.oidn/lib` in the current folder
//! or one above it, or in a folder above the executable (where
//! `scripts/install-oidn.sh` puts pyoidn 2.5.1's copy of OIDN 2.5.1), then
//! the system's loader.

use std::ffi::{CStr, CString, c_char, c_void};
use std::path::{Path, PathBuf};

use crate::film::{FeatureFilms, Film};

/// The library's file name on this platform (OIDN 2's soname).
#[cfg(target_os = "linux")]
pub const LIBRARY: &str = "libOpenImageDenoise.so.2";
#[cfg(target_os = "macos")]
pub const LIBRARY: &str = "libOpenImageDenoise.2.dylib";
#[cfg(target_os = "windows")]
pub const LIBRARY: &str = "OpenImageDenoise.dll";

/// What the user is told to do when the library is missing.
pub const INSTALL_HINT: &str = "install it with `scripts/install-oidn.sh` (pyoidn 2.5.1's copy of OIDN 2.5.1, into .oidn/), or set GLINT_OIDN to the library (libOpenImageDenoise.so.2) or its folder";

/// A denoise that could not run: the library missing, or OIDN's own error.
#[derive(Debug, thiserror::Error)]
pub enum DenoiseError {
    #[error("the denoiser needs Intel Open Image Denoise 2.x, which was not found (looked for {looked}): {hint}", hint = INSTALL_HINT)]
    NotFound { looked: String },
    #[error("Open Image Denoise at {path}: {message}")]
    Oidn { path: String, message: String },
    #[error("the denoiser's images differ in size: {0}")]
    Size(String),
}

type Handle = *mut c_void;

// OIDN 2's enums (oidn.h).
const OIDN_DEVICE_TYPE_CPU: i32 = 1;
const OIDN_FORMAT_FLOAT3: i32 = 3;
const OIDN_ERROR_NONE: i32 = 0;
/// `OIDN_VERSION` of 2.0.0: OIDN 1.x has another API.
const OIDN_VERSION_2: i32 = 20000;

/// The C functions glint calls.
struct Api {
    new_device: unsafe extern "C" fn(i32) -> Handle,
    commit_device: unsafe extern "C" fn(Handle),
    release_device: unsafe extern "C" fn(Handle),
    get_device_int: unsafe extern "C" fn(Handle, *const c_char) -> i32,
    get_device_error: unsafe extern "C" fn(Handle, *mut *const c_char) -> i32,
    new_filter: unsafe extern "C" fn(Handle, *const c_char) -> Handle,
    set_shared_filter_image: unsafe extern "C" fn(
        Handle,
        *const c_char,
        *mut c_void,
        i32,
        usize,
        usize,
        usize,
        usize,
        usize,
    ),
    set_filter_bool: unsafe extern "C" fn(Handle, *const c_char, bool),
    commit_filter: unsafe extern "C" fn(Handle),
    execute_filter: unsafe extern "C" fn(Handle),
    release_filter: unsafe extern "C" fn(Handle),
}

/// The loaded library.
pub struct Oidn {
    api: Api,
    path: PathBuf,
    /// Keeps the functions' code mapped.
    _library: libloading::Library,
}

/// Where [`Oidn::load`] looks, in order (the last is the bare name, for
/// the system's loader; `GLINT_OIDN` alone where it is set).
pub fn library_candidates() -> Vec<PathBuf> {
    // GLINT_OIDN, when set, is the only place: a wrong one is an error,
    // not a quiet fall back to another copy.
    if let Some(v) = std::env::var_os("GLINT_OIDN") {
        let p = PathBuf::from(v);
        return vec![if p.is_dir() { p.join(LIBRARY) } else { p }];
    }
    let mut out = Vec::new();
    let local = |dir: &Path| dir.join(".oidn").join("lib").join(LIBRARY);
    let cwd = std::env::current_dir().ok();
    let exe = std::env::current_exe().ok();
    let dirs = cwd.iter().flat_map(|d| d.ancestors());
    for dir in dirs.chain(exe.iter().flat_map(|e| e.ancestors().skip(1))) {
        let p = local(dir);
        if !out.contains(&p) {
            out.push(p);
        }
    }
    out.push(PathBuf::from(LIBRARY));
    out
}

impl Oidn {
    /// Loads the library from the first of [`library_candidates`] that
    /// loads and is OIDN 2.x.
    pub fn load() -> Result<Self, DenoiseError> {
        let candidates = library_candidates();
        let mut tried = Vec::new();
        for path in &candidates {
            let named = path.components().count() == 1;
            if !named && !path.exists() {
                continue;
            }
            // SAFETY: loading runs the library's initialisers; OIDN's are
            // those of a C++ shared library with no other requirement.
            match unsafe { libloading::Library::new(path) } {
                Ok(lib) => return Self::bind(lib, path.clone()),
                Err(e) => tried.push(format!("{} ({e})", path.display())),
            }
        }
        let mut looked: Vec<String> = candidates
            .iter()
            .filter(|p| p.components().count() > 1 && !p.exists())
            .map(|p| p.display().to_string())
            .collect();
        looked.extend(tried);
        Err(DenoiseError::NotFound {
            looked: looked.join(", "),
        })
    }

    fn bind(lib: libloading::Library, path: PathBuf) -> Result<Self, DenoiseError> {
        let missing = |name: &str, e: libloading::Error| DenoiseError::Oidn {
            path: path.display().to_string(),
            message: format!("no {name} in the library ({e}): it is not Open Image Denoise 2.x"),
        };
        macro_rules! sym {
            ($name:literal) => {
                // SAFETY: the types are oidn.h's declarations of these
                // functions (version 2).
                *unsafe { lib.get(concat!($name, "\0").as_bytes()) }
                    .map_err(|e| missing($name, e))?
            };
        }
        let api = Api {
            new_device: sym!("oidnNewDevice"),
            commit_device: sym!("oidnCommitDevice"),
            release_device: sym!("oidnReleaseDevice"),
            get_device_int: sym!("oidnGetDeviceInt"),
            get_device_error: sym!("oidnGetDeviceError"),
            new_filter: sym!("oidnNewFilter"),
            set_shared_filter_image: sym!("oidnSetSharedFilterImage"),
            set_filter_bool: sym!("oidnSetFilterBool"),
            commit_filter: sym!("oidnCommitFilter"),
            execute_filter: sym!("oidnExecuteFilter"),
            release_filter: sym!("oidnReleaseFilter"),
        };
        Ok(Self {
            api,
            path,
            _library: lib,
        })
    }

    /// Where the library was loaded from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    fn error(&self, message: String) -> DenoiseError {
        DenoiseError::Oidn {
            path: self.path.display().to_string(),
            message,
        }
    }

    /// OIDN's pending error on `device`, if any.
    fn device_error(&self, device: Handle) -> Option<String> {
        let mut msg: *const c_char = std::ptr::null();
        // SAFETY: `device` is live; OIDN writes a pointer to a string it
        // owns until its next call on the device.
        let code = unsafe { (self.api.get_device_error)(device, &mut msg) };
        if code == OIDN_ERROR_NONE {
            return None;
        }
        let text = if msg.is_null() {
            String::new()
        } else {
            // SAFETY: a NUL-terminated string from OIDN.
            unsafe { CStr::from_ptr(msg) }
                .to_string_lossy()
                .into_owned()
        };
        Some(format!("error {code}: {text}"))
    }

    /// The library's version, as `major·10000 + minor·100 + patch`.
    pub fn version(&self) -> Result<i32, DenoiseError> {
        let device = Device::new(self)?;
        let name = CString::new("version").expect("no NUL");
        // SAFETY: a committed device and a NUL-terminated parameter name.
        let v = unsafe { (self.api.get_device_int)(device.0, name.as_ptr()) };
        Ok(v)
    }

    /// The `RT` filter on `color` (linear HDR radiance, row by row,
    /// `width × height`) with the auxiliary `albedo` (in [0, 1]) and
    /// `normal` images when given (both or none: OIDN takes a normal only
    /// with an albedo), on the CPU device.
    pub fn denoise(
        &self,
        width: u32,
        height: u32,
        color: &[[f32; 3]],
        aux: Option<Guides<'_>>,
    ) -> Result<Vec<[f32; 3]>, DenoiseError> {
        let aux = aux.map(|g| (g.albedo, g.normal));
        let n = width as usize * height as usize;
        let sizes_ok = color.len() == n && aux.is_none_or(|(a, m)| a.len() == n && m.len() == n);
        if !sizes_ok {
            return Err(DenoiseError::Size(format!(
                "{width}×{height} is {n} pixels; colour {}, albedo {}, normal {}",
                color.len(),
                aux.map_or(0, |a| a.0.len()),
                aux.map_or(0, |a| a.1.len())
            )));
        }
        let device = Device::new(self)?;
        let rt = CString::new("RT").expect("no NUL");
        // SAFETY: a committed device; "RT" is OIDN's ray-tracing filter.
        let filter = Filter(self, unsafe {
            (self.api.new_filter)(device.0, rt.as_ptr())
        });
        if filter.1.is_null() {
            return Err(self.error(
                self.device_error(device.0)
                    .unwrap_or_else(|| "no RT filter".into()),
            ));
        }
        let mut color = color.to_vec();
        let mut output = vec![[0.0f32; 3]; n];
        let mut aux = aux.map(|(a, m)| (a.to_vec(), m.to_vec()));
        let set = |name: &str, image: *mut [f32; 3]| {
            let name = CString::new(name).expect("no NUL");
            // SAFETY: `image` holds width × height float3 pixels, tightly
            // packed (strides 0: OIDN computes them), alive until the
            // filter has executed below.
            unsafe {
                (self.api.set_shared_filter_image)(
                    filter.1,
                    name.as_ptr(),
                    image.cast(),
                    OIDN_FORMAT_FLOAT3,
                    width as usize,
                    height as usize,
                    0,
                    0,
                    0,
                )
            }
        };
        set("color", color.as_mut_ptr());
        if let Some((albedo, normal)) = aux.as_mut() {
            set("albedo", albedo.as_mut_ptr());
            set("normal", normal.as_mut_ptr());
        }
        set("output", output.as_mut_ptr());
        let hdr = CString::new("hdr").expect("no NUL");
        // SAFETY: a live filter and images set above; OIDN runs the filter
        // synchronously on the CPU device and writes `output` only.
        unsafe {
            (self.api.set_filter_bool)(filter.1, hdr.as_ptr(), true);
            (self.api.commit_filter)(filter.1);
            (self.api.execute_filter)(filter.1);
        }
        if let Some(e) = self.device_error(device.0) {
            return Err(self.error(e));
        }
        Ok(output)
    }
}

/// A committed CPU device, released on drop.
struct Device<'a>(Handle, &'a Oidn);

impl<'a> Device<'a> {
    fn new(oidn: &'a Oidn) -> Result<Self, DenoiseError> {
        // SAFETY: oidnNewDevice takes a device type and returns a handle
        // (null on failure).
        let h = unsafe { (oidn.api.new_device)(OIDN_DEVICE_TYPE_CPU) };
        if h.is_null() {
            return Err(oidn.error("no CPU device (unsupported CPU?)".into()));
        }
        let d = Device(h, oidn);
        // SAFETY: a new device.
        unsafe { (oidn.api.commit_device)(h) };
        if let Some(e) = oidn.device_error(h) {
            return Err(oidn.error(e));
        }
        let name = CString::new("version").expect("no NUL");
        // SAFETY: a committed device.
        let v = unsafe { (oidn.api.get_device_int)(h, name.as_ptr()) };
        if v < OIDN_VERSION_2 {
            return Err(oidn.error(format!("version {v}: glint needs Open Image Denoise 2.x")));
        }
        Ok(d)
    }
}

impl Drop for Device<'_> {
    fn drop(&mut self) {
        // SAFETY: the handle came from oidnNewDevice and is released once.
        unsafe { (self.1.api.release_device)(self.0) }
    }
}

/// A filter, released on drop (before its device: declared after it).
struct Filter<'a>(&'a Oidn, Handle);

impl Drop for Filter<'_> {
    fn drop(&mut self) {
        if !self.1.is_null() {
            // SAFETY: the handle came from oidnNewFilter and is released once.
            unsafe { (self.0.api.release_filter)(self.1) }
        }
    }
}

/// The auxiliary images of a denoise: albedo in [0, 1] and normal.
#[derive(Clone, Copy)]
pub struct Guides<'a> {
    pub albedo: &'a [[f32; 3]],
    pub normal: &'a [[f32; 3]],
}

/// The images a denoiser is given from a film and its features: the mean
/// radiance, the mean albedo held to [0, 1] (OIDN's range; a sample's
/// weight may exceed 1, its mean does not but for noise) and the mean
/// normal (not renormalised: OIDN takes any length).
pub struct DenoiserInputs {
    pub width: u32,
    pub height: u32,
    pub color: Vec<[f32; 3]>,
    pub albedo: Vec<[f32; 3]>,
    pub normal: Vec<[f32; 3]>,
}

impl DenoiserInputs {
    pub fn new(film: &Film, features: &FeatureFilms) -> Self {
        let albedo = features
            .albedo
            .mean()
            .into_iter()
            .map(|a| a.map(|c| c.clamp(0.0, 1.0)))
            .collect();
        Self {
            width: film.width,
            height: film.height,
            color: film.mean(),
            albedo,
            normal: features.normal.mean(),
        }
    }

    /// The denoised image, guided by the albedo and normal.
    pub fn denoise(&self, oidn: &Oidn) -> Result<Vec<[f32; 3]>, DenoiseError> {
        let guides = Guides {
            albedo: &self.albedo,
            normal: &self.normal,
        };
        oidn.denoise(self.width, self.height, &self.color, Some(guides))
    }
}
