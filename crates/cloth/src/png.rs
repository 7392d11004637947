//! PNG output: RGBA8, one zlib stream (flate2, pure Rust), filter 0 (none) per row.

use std::io::Write;

use crate::render::Image;

fn crc32(bytes: &[u8]) -> u32 {
    let mut c = 0xFFFF_FFFFu32;
    for &b in bytes {
        c ^= u32::from(b);
        for _ in 0..8 {
            c = if c & 1 != 0 {
                0xEDB8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
        }
    }
    !c
}

fn chunk(out: &mut Vec<u8>, kind: &[u8; 4], data: &[u8]) {
    out.extend_from_slice(&(data.len() as u32).to_be_bytes());
    let start = out.len();
    out.extend_from_slice(kind);
    out.extend_from_slice(data);
    let crc = crc32(&out[start..]);
    out.extend_from_slice(&crc.to_be_bytes());
}

/// The PNG file bytes of `image`.
pub fn encode(image: &Image) -> Vec<u8> {
    let mut raw = Vec::with_capacity(image.rgba.len() + image.height as usize);
    let row = 4 * image.width as usize;
    for y in 0..image.height as usize {
        raw.push(0);
        raw.extend_from_slice(&image.rgba[y * row..(y + 1) * row]);
    }
    let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::best());
    z.write_all(&raw).expect("in-memory write");
    let idat = z.finish().expect("in-memory write");
    let mut ihdr = Vec::new();
    ihdr.extend_from_slice(&image.width.to_be_bytes());
    ihdr.extend_from_slice(&image.height.to_be_bytes());
    ihdr.extend_from_slice(&[8, 6, 0, 0, 0]);
    let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
    chunk(&mut out, b"IHDR", &ihdr);
    chunk(&mut out, b"IDAT", &idat);
    chunk(&mut out, b"IEND", &[]);
    out
}

/// Writes `image` to `path` as PNG.
///
/// # Errors
/// I/O errors.
pub fn write(path: &std::path::Path, image: &Image) -> std::io::Result<()> {
    std::fs::write(path, encode(image))
}

#[cfg(test)]
mod tests {
    #[test]
    fn crc_of_iend_is_the_standard_one() {
        assert_eq!(super::crc32(b"IEND"), 0xAE42_6082);
    }
}
