//! PNG output of a rendered [`Image`] (RGBA8), through the `png` crate.

use crate::render::Image;

/// The PNG file bytes of `image`.
pub fn encode(image: &Image) -> Vec<u8> {
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, image.width, image.height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::High);
    let mut writer = encoder.write_header().expect("in-memory write");
    writer
        .write_image_data(&image.rgba)
        .expect("an RGBA8 image of its own size");
    writer.finish().expect("in-memory write");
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
    use super::*;

    #[test]
    fn decodes_back_to_the_same_pixels() {
        let image = Image {
            width: 3,
            height: 2,
            rgba: (0..24).map(|i| (i * 10) as u8).collect(),
        };
        let bytes = encode(&image);
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (3, 2));
        assert_eq!(&buf[..info.buffer_size()], &image.rgba[..]);
    }
}
