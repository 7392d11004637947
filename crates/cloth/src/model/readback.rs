//! Reading the cloth's state back (copies and waits: for pictures, checks and tests).

use super::Cloth;
use crate::Error;

impl Cloth {
    /// Positions (xyz + inverse mass), read back (a copy and a wait: for pictures and checks).
    ///
    /// # Errors
    /// Mapping errors.
    pub async fn read_positions(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<Vec<[f32; 4]>, Error> {
        read_vec4(device, queue, &self.positions, self.num_verts).await
    }

    /// The positions before this step's integrate.
    ///
    /// # Errors
    /// Mapping errors.
    pub async fn read_prev(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<Vec<[f32; 4]>, Error> {
        read_vec4(device, queue, &self.prev, self.num_verts).await
    }

    /// Which vertices a contact moved in the last step.
    ///
    /// # Errors
    /// Mapping errors.
    pub async fn read_touched(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<Vec<u32>, Error> {
        let bytes =
            selvedge::gpu::copy_and_read(device, queue, &self.touched, 4 * self.num_verts as u64)
                .await?;
        Ok(bytemuck::cast_slice(&bytes).to_vec())
    }
}

async fn read_vec4(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    b: &wgpu::Buffer,
    n: u32,
) -> Result<Vec<[f32; 4]>, Error> {
    let bytes = selvedge::gpu::copy_and_read(device, queue, b, 16 * n as u64).await?;
    Ok(bytemuck::cast_slice(&bytes).to_vec())
}
