//! The file formats a figure can be written in, chosen by the output's extension.

use std::path::Path;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Svg,
    Png,
}

impl Format {
    /// The format `path`'s extension names (case-insensitive), or why none does.
    pub fn from_path(path: &Path) -> Result<Format, String> {
        let extension = path
            .extension()
            .map(|extension| extension.to_string_lossy().to_ascii_lowercase());
        match extension.as_deref() {
            Some("svg") => Ok(Format::Svg),
            Some("png") => Ok(Format::Png),
            Some(other) => Err(format!(
                "cannot write a `.{other}` figure: name the output `.svg` or `.png`"
            )),
            None => Err("the output has no extension: name it `.svg` or `.png`".to_owned()),
        }
    }
}

/// `rgb` (8-bit RGB rows, top to bottom, as plotters' bitmap backend fills
/// them) encoded as a PNG file.
pub(super) fn encode_png(rgb: &[u8], (width, height): (u32, u32)) -> Result<Vec<u8>, String> {
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::Best);
    let failed = |error: png::EncodingError| format!("cannot encode the PNG: {error}");
    let mut writer = encoder.write_header().map_err(failed)?;
    writer.write_image_data(rgb).map_err(failed)?;
    writer.finish().map_err(failed)?;
    Ok(bytes)
}
