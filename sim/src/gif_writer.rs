//! An animated GIF built in memory from RGB frames of one size.
//!
//! One global palette: NeuQuant (`color_quant`) trained on the first frame, plus the reserved
//! colours a caller draws with (overlay text, banners), plus one transparent index. Each later
//! frame is written as the rectangle that changed since the previous one, its unchanged pixels
//! transparent, so a mostly still background costs almost nothing.

use std::borrow::Cow;

use color_quant::NeuQuant;
use gif::{DisposalMethod, Encoder, Frame, Repeat};

/// The palette index left transparent in every frame after the first.
const TRANSPARENT: u8 = 255;
/// Bits per channel of the colour → palette index table.
const LUT_BITS: u32 = 5;
/// NeuQuant's sampling factor (1 best, 30 fastest); only the first frame is sampled.
const SAMPLE_FACTOR: i32 = 10;

/// Why a GIF could not be made.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum GifError {
    /// The frame is larger than a GIF holds (65535 px a side) or empty.
    Size(u32, u32),
    /// The RGB buffer's length is not width × height × 3.
    Length {
        expected: usize,
        got: usize,
    },
    /// More reserved colours than the palette holds.
    Reserved(usize),
    Encode(String),
}

impl std::fmt::Display for GifError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Size(w, h) => write!(f, "a GIF frame of {w}x{h} px is not possible"),
            Self::Length { expected, got } => {
                write!(f, "an RGB frame of {got} bytes, expected {expected}")
            }
            Self::Reserved(n) => write!(f, "{n} reserved colours do not fit a GIF palette"),
            Self::Encode(m) => write!(f, "GIF encoding: {m}"),
        }
    }
}

impl std::error::Error for GifError {}

fn encode_error(e: gif::EncodingError) -> GifError {
    GifError::Encode(e.to_string())
}

/// The palette and the table mapping a 15-bit colour to its nearest palette entry.
struct Palette {
    rgb: Vec<u8>,
    lut: Vec<u8>,
}

impl Palette {
    fn train(first: &[u8], reserved: &[[u8; 3]]) -> Self {
        let learned = TRANSPARENT as usize - reserved.len();
        let rgba: Vec<u8> = first
            .chunks_exact(3)
            .flat_map(|p| [p[0], p[1], p[2], 255])
            .collect();
        let mut rgb = NeuQuant::new(SAMPLE_FACTOR, learned, &rgba).color_map_rgb();
        rgb.truncate(learned * 3);
        rgb.extend(reserved.iter().flatten());
        let colours: Vec<[i32; 3]> = rgb
            .chunks_exact(3)
            .map(|c| [c[0].into(), c[1].into(), c[2].into()])
            .collect();
        let levels = 1u32 << LUT_BITS;
        let centre = |v: u32| ((v << (8 - LUT_BITS)) | (1 << (7 - LUT_BITS))) as i32;
        let lut = (0..levels.pow(3))
            .map(|key| {
                let q = [
                    centre(key >> (2 * LUT_BITS)),
                    centre((key >> LUT_BITS) & (levels - 1)),
                    centre(key & (levels - 1)),
                ];
                let distance = |c: &[i32; 3]| (0..3).map(|i| (c[i] - q[i]).pow(2)).sum::<i32>();
                (0..colours.len())
                    .min_by_key(|&i| distance(&colours[i]))
                    .unwrap_or(0) as u8
            })
            .collect();
        rgb.resize(3 * (TRANSPARENT as usize + 1), 0);
        Self { rgb, lut }
    }

    fn index(&self, p: &[u8]) -> u8 {
        let s = 8 - LUT_BITS;
        let key = (usize::from(p[0] >> s) << (2 * LUT_BITS))
            | (usize::from(p[1] >> s) << LUT_BITS)
            | usize::from(p[2] >> s);
        self.lut[key]
    }
}

/// An animated GIF being written to memory.
pub struct GifWriter {
    width: u16,
    height: u16,
    /// Delay of a frame, 1/100 s.
    delay_cs: u16,
    reserved: Vec<[u8; 3]>,
    palette: Option<Palette>,
    encoder: Option<Encoder<Vec<u8>>>,
    /// Palette indices of the frame shown now.
    shown: Vec<u8>,
    frames: usize,
}

impl GifWriter {
    /// A looping GIF of `width` × `height` px showing each frame for `delay_cs` / 100 s;
    /// `reserved` colours are kept exact in the palette.
    pub fn new(
        width: u32,
        height: u32,
        delay_cs: u16,
        reserved: &[[u8; 3]],
    ) -> Result<Self, GifError> {
        let side = |v: u32| u16::try_from(v).ok().filter(|&v| v > 0);
        let (Some(w), Some(h)) = (side(width), side(height)) else {
            return Err(GifError::Size(width, height));
        };
        if reserved.len() >= TRANSPARENT as usize {
            return Err(GifError::Reserved(reserved.len()));
        }
        Ok(Self {
            width: w,
            height: h,
            delay_cs,
            reserved: reserved.to_vec(),
            palette: None,
            encoder: None,
            shown: Vec::new(),
            frames: 0,
        })
    }

    /// Frames written so far.
    pub fn frames(&self) -> usize {
        self.frames
    }

    /// Append an RGB frame (row-major, top row first).
    pub fn push(&mut self, rgb: &[u8]) -> Result<(), GifError> {
        let (w, h) = (usize::from(self.width), usize::from(self.height));
        if rgb.len() != w * h * 3 {
            return Err(GifError::Length {
                expected: w * h * 3,
                got: rgb.len(),
            });
        }
        let palette = self
            .palette
            .get_or_insert_with(|| Palette::train(rgb, &self.reserved));
        let indices: Vec<u8> = rgb.chunks_exact(3).map(|p| palette.index(p)).collect();
        let frame = if self.encoder.is_none() {
            let mut encoder = Encoder::new(Vec::new(), self.width, self.height, &palette.rgb)
                .map_err(encode_error)?;
            encoder.set_repeat(Repeat::Infinite).map_err(encode_error)?;
            self.encoder = Some(encoder);
            self.frame(0, 0, self.width, self.height, indices.clone())
        } else {
            self.changes(&indices)
        };
        self.write(&frame)?;
        self.shown = indices;
        Ok(())
    }

    /// Keep the frame shown now on screen `delay_cs` / 100 s longer (a 1-pixel transparent
    /// frame); nothing before the first frame.
    pub fn hold(&mut self, delay_cs: u16) -> Result<(), GifError> {
        if self.encoder.is_none() {
            return Ok(());
        }
        let mut frame = self.frame(0, 0, 1, 1, vec![TRANSPARENT]);
        frame.delay = delay_cs;
        self.write(&frame)
    }

    /// The GIF file's bytes.
    pub fn finish(self) -> Result<Vec<u8>, GifError> {
        match self.encoder {
            Some(encoder) => encoder.into_inner().map_err(encode_error),
            None => Err(GifError::Encode("no frames".into())),
        }
    }

    fn write(&mut self, frame: &Frame<'_>) -> Result<(), GifError> {
        if let Some(encoder) = self.encoder.as_mut() {
            encoder.write_frame(frame).map_err(encode_error)?;
        }
        self.frames += 1;
        Ok(())
    }

    fn frame(
        &self,
        left: u16,
        top: u16,
        width: u16,
        height: u16,
        buffer: Vec<u8>,
    ) -> Frame<'static> {
        Frame {
            delay: self.delay_cs,
            dispose: DisposalMethod::Keep,
            transparent: Some(TRANSPARENT),
            left,
            top,
            width,
            height,
            buffer: Cow::Owned(buffer),
            ..Frame::default()
        }
    }

    /// The rectangle of `indices` that differs from the frame shown, unchanged pixels
    /// transparent (a 1-pixel transparent frame when nothing changed).
    fn changes(&self, indices: &[u8]) -> Frame<'static> {
        let w = usize::from(self.width);
        let (mut x0, mut y0, mut x1, mut y1) = (w, usize::MAX, 0, 0);
        for (i, (a, b)) in indices.iter().zip(&self.shown).enumerate() {
            if a != b {
                let (x, y) = (i % w, i / w);
                x0 = x0.min(x);
                x1 = x1.max(x);
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
        }
        if y0 == usize::MAX {
            return self.frame(0, 0, 1, 1, vec![TRANSPARENT]);
        }
        let buffer = (y0..=y1)
            .flat_map(|y| (x0..=x1).map(move |x| y * w + x))
            .map(|i| {
                if indices[i] == self.shown[i] {
                    TRANSPARENT
                } else {
                    indices[i]
                }
            })
            .collect();
        // In range: x, y < width, height ≤ u16::MAX.
        self.frame(
            x0 as u16,
            y0 as u16,
            (x1 - x0 + 1) as u16,
            (y1 - y0 + 1) as u16,
            buffer,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decode(bytes: &[u8]) -> Vec<Vec<u8>> {
        let mut options = gif::DecodeOptions::new();
        options.set_color_output(gif::ColorOutput::RGBA);
        let mut decoder = options.read_info(bytes).expect("a GIF");
        let (w, h) = (decoder.width() as usize, decoder.height() as usize);
        let mut canvas = vec![0u8; w * h * 4];
        let mut out = Vec::new();
        while let Some(frame) = decoder.read_next_frame().expect("a frame") {
            for y in 0..frame.height as usize {
                for x in 0..frame.width as usize {
                    let src = &frame.buffer[4 * (y * frame.width as usize + x)..][..4];
                    if src[3] != 0 {
                        let dst = 4 * ((y + frame.top as usize) * w + x + frame.left as usize);
                        canvas[dst..dst + 4].copy_from_slice(src);
                    }
                }
            }
            out.push(canvas.clone());
        }
        out
    }

    fn image(w: usize, h: usize, f: impl Fn(usize, usize) -> [u8; 3]) -> Vec<u8> {
        (0..h)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .flat_map(|(x, y)| f(x, y))
            .collect()
    }

    #[test]
    fn frames_decode_exactly_to_the_quantized_pictures() {
        let (w, h) = (240, 135);
        let gradient = |x: usize, y: usize| [x as u8, (y * 2) as u8, 128];
        let first = image(w, h, gradient);
        let second = image(w, h, |x, y| {
            if (100..140).contains(&x) && (5..30).contains(&y) {
                [255, 0, 0]
            } else {
                gradient(x, y)
            }
        });
        let mut gif = GifWriter::new(w as u32, h as u32, 4, &[[255, 0, 0]]).unwrap();
        gif.push(&first).unwrap();
        gif.push(&second).unwrap();
        gif.push(&second).unwrap();
        gif.hold(100).unwrap();
        assert_eq!(gif.frames(), 4);
        let palette = gif.palette.as_ref().unwrap();
        let quantized = |rgb: &[u8]| -> Vec<u8> {
            rgb.chunks_exact(3)
                .flat_map(|p| {
                    let i = 3 * usize::from(palette.index(p));
                    [palette.rgb[i], palette.rgb[i + 1], palette.rgb[i + 2], 255]
                })
                .collect()
        };
        let wanted = [quantized(&first), quantized(&second)];
        // 32400 distinct colours in 252: at most a palette cell's half-width plus the table's.
        let worst = wanted[0]
            .chunks_exact(4)
            .zip(first.chunks_exact(3))
            .flat_map(|(d, s)| (0..3).map(move |i| d[i].abs_diff(s[i])))
            .max();
        assert!(worst <= Some(32), "palette error {worst:?}");
        let frames = decode(&gif.finish().unwrap());
        assert_eq!(frames.len(), 4);
        // Changed rectangles and transparency rebuild each frame exactly.
        for (k, i) in [0, 1, 1, 1].into_iter().enumerate() {
            assert!(frames[k] == wanted[i], "frame {k} differs");
        }
        // The reserved colour is exact.
        let p = 4 * (10 * w + 120);
        assert_eq!(&frames[1][p..p + 3], &[255, 0, 0]);
    }

    #[test]
    fn bad_frames_are_errors() {
        assert_eq!(
            GifWriter::new(0, 10, 4, &[]).err(),
            Some(GifError::Size(0, 10))
        );
        let mut gif = GifWriter::new(4, 4, 4, &[]).unwrap();
        assert_eq!(
            gif.push(&[0; 5]),
            Err(GifError::Length {
                expected: 48,
                got: 5
            })
        );
        assert!(gif.finish().is_err());
    }
}
