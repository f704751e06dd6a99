//! Copies of the GPU's buffers back to the CPU: the accumulation as a
//! [`Film`], the preview, and the scene arrays an edit uploads (for tests).

use glint_core::film::Film;

use super::GpuRenderer;
use crate::device::GpuError;
use crate::layout::{GpuMaterial, Light, MaterialTextures};

impl GpuRenderer {
    /// The preview's samples, `ceil(width/8) × ceil(height/8)` RGBA.
    pub fn read_preview(&self) -> Result<Vec<[f32; 4]>, GpuError> {
        Ok(bytemuck::pod_collect_to_vec(
            &self.read_buffer(&self.preview_buf, self.preview_buf.size())?,
        ))
    }

    /// Copies `size` bytes of a `COPY_SRC` buffer back to the CPU.
    fn read_buffer(&self, src: &wgpu::Buffer, size: u64) -> Result<Vec<u8>, GpuError> {
        self.ctx.check_lost()?;
        let staging = self.ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut enc = self.ctx.device.create_command_encoder(&Default::default());
        enc.copy_buffer_to_buffer(src, 0, &staging, 0, size);
        self.ctx.queue.submit([enc.finish()]);
        self.ctx.read_mapped(&staging)
    }

    /// The materials as the GPU holds them (what an edit uploaded).
    pub fn read_materials(&self) -> Result<Vec<GpuMaterial>, GpuError> {
        let bytes = self.read_buffer(&self.material_buf, self.material_buf.size())?;
        Ok(bytemuck::pod_collect_to_vec(&bytes))
    }

    /// The light set as the GPU holds it.
    pub fn read_lights(&self) -> Result<Vec<Light>, GpuError> {
        let bytes = self.read_buffer(&self.light_buf, self.light_buf.size())?;
        Ok(bytemuck::pod_collect_to_vec(&bytes))
    }

    /// The texture factors and slots as the GPU holds them.
    pub fn read_material_textures(&self) -> Result<Vec<MaterialTextures>, GpuError> {
        let buf = &self.material_textures_buf;
        let bytes = self.read_buffer(buf, buf.size())?;
        Ok(bytemuck::pod_collect_to_vec(&bytes))
    }

    /// Copies the accumulation back: a [`Film`] with the GPU's f32 sums.
    /// Mid-pass, the rows the pass has reached hold one sample more than
    /// `passes`: call [`GpuRenderer::complete_pass`] first for an image.
    pub fn readback(&self) -> Result<Film, GpuError> {
        let size = u64::from(self.width) * u64::from(self.height) * 16;
        let read = |src: &wgpu::Buffer| -> Result<Vec<[f32; 4]>, GpuError> {
            Ok(bytemuck::pod_collect_to_vec(&self.read_buffer(src, size)?))
        };
        let sum = read(&self.accum)?;
        let sum_sq = read(&self.accum_sq)?;
        let mut film = Film::new(self.width, self.height);
        film.passes = self.passes;
        for (i, (s, s2)) in sum.iter().zip(&sum_sq).enumerate() {
            film.sum[i] = [s[0], s[1], s[2]].map(f64::from);
            film.sum_sq[i] = [s2[0], s2[1], s2[2]].map(f64::from);
            film.dropped += s[3] as u64;
        }
        Ok(film)
    }

    /// Copies the denoiser's features back, where they are kept: their
    /// f32 sums (no squares: their `sum_sq` is 0).
    pub fn read_features(&self) -> Result<Option<glint_core::film::FeatureFilms>, GpuError> {
        let Some(buf) = &self.features_buf else {
            return Ok(None);
        };
        let size = u64::from(self.width) * u64::from(self.height) * 32;
        let words: Vec<[f32; 4]> = bytemuck::pod_collect_to_vec(&self.read_buffer(buf, size)?);
        let mut f = glint_core::film::FeatureFilms::new(self.width, self.height);
        f.albedo.passes = self.passes;
        f.normal.passes = self.passes;
        for (i, pair) in words.chunks_exact(2).enumerate() {
            f.albedo.sum[i] = [pair[0][0], pair[0][1], pair[0][2]].map(f64::from);
            f.normal.sum[i] = [pair[1][0], pair[1][1], pair[1][2]].map(f64::from);
        }
        Ok(Some(f))
    }
}
