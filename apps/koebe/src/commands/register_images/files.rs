//! The files of `koebe register-images`: grey images in (PNG, TIFF; 8 or 16 bit grey, RGB taken
//! as its luminance), landmark points, and the warped image and displacement field out, every
//! bad entry refused with its file (and line).

use crate::output::{create_parent, write_text};
use anyhow::{anyhow, bail, Context, Result};
use image::{DynamicImage, ImageBuffer, Luma};
use koebe_mesh::io::data_lines;
use koebe_qc::GreyImage;
use std::path::Path;
use tiff::encoder::colortype::ColorType;
use tiff::tags::{PhotometricInterpretation, SampleFormat, Tag};

/// A grey image read from a file, with the bit depth of its channels (8 or 16, 32 for float
/// TIFF) to write results in.
pub struct LoadedImage {
    /// Values in `[0, 1]` (integer images scaled by their largest value).
    pub image: GreyImage,
    /// Bits per channel of the file.
    pub bits: u8,
}

/// Reads a PNG or TIFF as grey values in `[0, 1]`: grey as it is, RGB(A) as its luminance
/// (Rec. 709 weights, as the `image` crate converts).
pub fn read_image(path: &Path) -> Result<LoadedImage> {
    let decoded = image::ImageReader::open(path)
        .with_context(|| format!("cannot read {}", path.display()))?
        .with_guessed_format()
        .with_context(|| format!("cannot read {}", path.display()))?
        .decode()
        .map_err(|e| {
            anyhow!(
                "{}: not a PNG or TIFF image this program reads: {e}",
                path.display()
            )
        })?;
    let bits = match &decoded {
        DynamicImage::ImageLuma8(_) | DynamicImage::ImageLumaA8(_) => 8,
        DynamicImage::ImageRgb8(_) | DynamicImage::ImageRgba8(_) => 8,
        DynamicImage::ImageRgb32F(_) | DynamicImage::ImageRgba32F(_) => 32,
        _ => 16,
    };
    let grey = decoded.to_luma32f();
    let (w, h) = grey.dimensions();
    let pixels = grey.into_raw().into_iter().map(f64::from).collect();
    let image = GreyImage::new(w as usize, h as usize, pixels)
        .map_err(|e| anyhow!("{}: {e}", path.display()))?;
    Ok(LoadedImage { image, bits })
}

/// Writes a grey image with values in `[0, 1]` as 8-bit or (for `bits > 8`) 16-bit grey, PNG or
/// TIFF by the name's extension.
pub fn write_image(path: &Path, image: &GreyImage, bits: u8) -> Result<()> {
    let dynamic = if bits > 8 {
        DynamicImage::ImageLuma16(grey_buffer(image, 65535.0, |v| v as u16)?)
    } else {
        DynamicImage::ImageLuma8(grey_buffer(image, 255.0, |v| v as u8)?)
    };
    image_format(path)?;
    create_parent(path)?;
    dynamic
        .save(path)
        .with_context(|| format!("cannot write {}", path.display()))
}

/// The grey levels of `image` (values clamped to `[0, 1]`) on `0..=top`, rounded and cast by `cast`.
fn grey_buffer<T: image::Primitive>(
    image: &GreyImage,
    top: f64,
    cast: fn(f64) -> T,
) -> Result<ImageBuffer<Luma<T>, Vec<T>>> {
    let (w, h) = (image.width() as u32, image.height() as u32);
    let data = image
        .pixels()
        .iter()
        .map(|&v| cast((v.clamp(0.0, 1.0) * top).round()))
        .collect();
    ImageBuffer::from_raw(w, h, data).ok_or_else(|| anyhow!("image buffer of the wrong size"))
}

/// Refuses an output name for an image that is neither PNG nor TIFF, and one for the field that
/// is neither CSV nor TIFF, before any work is done.
pub fn check_output_names(image: &Path, field: Option<&Path>) -> Result<()> {
    image_format(image)?;
    if let Some(field) = field {
        let csv = field.to_string_lossy().to_lowercase().ends_with(".csv");
        if !csv && !matches!(image_format(field), Ok(true)) {
            bail!(
                "{}: the field's name must end in .csv, .tif or .tiff",
                field.display()
            );
        }
    }
    Ok(())
}

/// Whether the name ends in `.png` or `.tif`/`.tiff` (any case); anything else is refused.
fn image_format(path: &Path) -> Result<bool> {
    let name = path.to_string_lossy().to_lowercase();
    if name.ends_with(".png") {
        Ok(false)
    } else if name.ends_with(".tif") || name.ends_with(".tiff") {
        Ok(true)
    } else {
        bail!(
            "{}: the image's name must end in .png, .tif or .tiff",
            path.display()
        )
    }
}

/// Landmark points of an image file: `x y` (pixels, column then row, pixel centres at whole
/// numbers) per line, `#` starting a comment. Refuses a line that is not two finite numbers, a
/// point outside the `width` by `height` image, a point listed twice and an empty file.
pub fn read_points(path: &Path, width: usize, height: usize) -> Result<Vec<([f64; 2], usize)>> {
    let (xmax, ymax) = ((width - 1) as f64, (height - 1) as f64);
    let mut out: Vec<([f64; 2], usize)> = Vec::new();
    for (line, content) in data_lines(path)? {
        let at = format!("{}:{line}", path.display());
        let numbers: Vec<f64> = content
            .split_whitespace()
            .map(|f| f.parse::<f64>().ok().filter(|x| x.is_finite()))
            .collect::<Option<_>>()
            .unwrap_or_default();
        let [x, y] = numbers[..] else {
            bail!("{at}: {content:?} is not a landmark (two numbers, x and y in pixels)");
        };
        if !(0.0..=xmax).contains(&x) || !(0.0..=ymax).contains(&y) {
            bail!(
                "{at}: the landmark ({x}, {y}) is outside the image ([0, {xmax}] x [0, {ymax}] \
                 pixels for {width} by {height})"
            );
        }
        if let Some((_, other)) = out.iter().find(|(p, _)| *p == [x, y]) {
            bail!("{at}: the landmark ({x}, {y}) is already given (line {other})");
        }
        out.push(([x, y], line));
    }
    if out.is_empty() {
        bail!("{} lists no landmark", path.display());
    }
    Ok(out)
}

/// Writes the displacement field (per pixel of the fixed image, row-major): CSV `x,y,dx,dy`
/// for `.csv`, a two-channel 32-bit float TIFF (dx, dy) for `.tif`/`.tiff`.
pub fn write_field(path: &Path, width: usize, field: &[[f64; 2]]) -> Result<()> {
    let name = path.to_string_lossy().to_lowercase();
    create_parent(path)?;
    if name.ends_with(".csv") {
        let mut csv = String::with_capacity(field.len() * 48 + 16);
        csv.push_str("x,y,dx,dy\n");
        for (k, d) in field.iter().enumerate() {
            csv.push_str(&format!(
                "{},{},{:.9e},{:.9e}\n",
                k % width,
                k / width,
                d[0],
                d[1]
            ));
        }
        return write_text(path, &csv);
    }
    check_output_names(Path::new("field.tif"), Some(path))?;
    let height = field.len() / width.max(1);
    let data: Vec<f32> = field
        .iter()
        .flat_map(|d| [d[0] as f32, d[1] as f32])
        .collect();
    let file =
        std::fs::File::create(path).with_context(|| format!("cannot write {}", path.display()))?;
    let write = || -> Result<(), tiff::TiffError> {
        let mut tiff = tiff::encoder::TiffEncoder::new(std::io::BufWriter::new(file))?;
        let mut image = tiff.new_image::<TwoChannelFloat>(width as u32, height as u32)?;
        // The second sample is unspecified extra data (not alpha).
        image.encoder().write_tag(Tag::ExtraSamples, &[0u16][..])?;
        image.write_data(&data)
    };
    write().map_err(|e| anyhow!("cannot write {}: {e}", path.display()))
}

/// Two 32-bit float samples per pixel (the displacement's x and y) for the TIFF encoder.
struct TwoChannelFloat;

impl ColorType for TwoChannelFloat {
    type Inner = f32;
    const TIFF_VALUE: PhotometricInterpretation = PhotometricInterpretation::BlackIsZero;
    const BITS_PER_SAMPLE: &'static [u16] = &[32, 32];
    const SAMPLE_FORMAT: &'static [SampleFormat] = &[SampleFormat::IEEEFP, SampleFormat::IEEEFP];

    /// Not used: the field is written without a predictor.
    fn horizontal_predict(row: &[f32], result: &mut Vec<f32>) {
        result.extend_from_slice(row);
    }
}
