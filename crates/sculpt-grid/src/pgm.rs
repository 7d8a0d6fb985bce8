//! PGM (Netpbm graymap) images: binary `P5` and plain `P2`.

use std::fs;
use std::path::{Path, PathBuf};

use crate::error::GridError;
use crate::grid::MAX_CELLS;

/// A grayscale image: `height` rows of `width` samples in `0..=maxval`,
/// row 0 at the top.
///
/// Built by [`GrayImage::parse_pgm`] or [`read_pgm`], or in code with
/// [`GrayImage::new`], which checks the shape.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub struct GrayImage {
    width: usize,
    height: usize,
    maxval: u16,
    pixels: Vec<u16>,
}

impl GrayImage {
    /// An image from its samples, row-major with row 0 at the top.
    ///
    /// # Errors
    /// [`GridError::ImageShape`] unless `width, height >= 1`, `maxval >= 1`,
    /// `pixels.len() == width * height` and `width * height <= MAX_CELLS`;
    /// [`GridError::ImageSample`] if a sample exceeds `maxval`.
    pub fn new(
        width: usize,
        height: usize,
        maxval: u16,
        pixels: Vec<u16>,
    ) -> Result<GrayImage, GridError> {
        let n = width.checked_mul(height).filter(|&n| n <= MAX_CELLS);
        if width == 0 || height == 0 || maxval == 0 || n != Some(pixels.len()) {
            return Err(GridError::ImageShape {
                width,
                height,
                maxval,
                len: pixels.len(),
            });
        }
        if let Some((index, &sample)) = pixels.iter().enumerate().find(|(_, s)| **s > maxval) {
            return Err(GridError::ImageSample {
                index,
                sample,
                maxval,
            });
        }
        Ok(GrayImage {
            width,
            height,
            maxval,
            pixels,
        })
    }

    /// Number of columns.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Number of rows.
    pub fn height(&self) -> usize {
        self.height
    }

    /// The largest sample value the image may hold (white).
    pub fn maxval(&self) -> u16 {
        self.maxval
    }

    /// The samples, row-major, row 0 at the top.
    pub fn pixels(&self) -> &[u16] {
        &self.pixels
    }

    /// The sample at `(row, col)`, or `None` outside the image.
    pub fn get(&self, row: usize, col: usize) -> Option<u16> {
        (row < self.height && col < self.width).then(|| self.pixels[row * self.width + col])
    }

    /// Parses a `P5` or `P2` image; errors name `source` (a file name or a
    /// label such as `<bytes>`).
    ///
    /// # Errors
    /// [`GridError::PgmMagic`], [`GridError::PgmTruncatedHeader`],
    /// [`GridError::PgmSyntax`], [`GridError::PgmMaxval`],
    /// [`GridError::PgmZeroSize`], [`GridError::TooLarge`],
    /// [`GridError::PgmTruncatedData`], [`GridError::PgmTruncatedSamples`] or
    /// [`GridError::PgmSample`].
    ///
    /// # Format
    ///
    /// The header is the magic number, then width, height and maxval in ASCII
    /// decimal, separated by whitespace (space, TAB, CR, LF). A comment runs from
    /// `#` to the next CR or LF and may appear anywhere before the raster; the CR
    /// or LF that ends it counts as whitespace (as libnetpbm reads it), so a
    /// comment can also end a number. After the maxval comes exactly one
    /// whitespace character (or a comment, whose line end is that character),
    /// then the raster.
    ///
    /// - `P5`: `height` rows of `width` samples, one byte each when
    ///   `maxval < 256`, else two bytes, most significant first.
    /// - `P2`: the samples in ASCII decimal, separated by whitespace; comments
    ///   are allowed between samples, as libnetpbm allows them.
    ///
    /// Data after the first image (Netpbm allows several per file) is ignored.
    /// Parsing never panics and allocates no more than the input can fill.
    pub fn parse_pgm(bytes: &[u8], source: impl AsRef<Path>) -> Result<GrayImage, GridError> {
        Parser {
            bytes,
            pos: 0,
            path: source.as_ref(),
        }
        .image()
    }

    /// The image encoded as binary PGM (`P5`), with the header
    /// `P5\n<width> <height>\n<maxval>\n`.
    pub fn to_p5(&self) -> Vec<u8> {
        let mut out = format!("P5\n{} {}\n{}\n", self.width, self.height, self.maxval).into_bytes();
        if self.maxval < 256 {
            out.extend(self.pixels.iter().map(|&s| s as u8));
        } else {
            out.extend(self.pixels.iter().flat_map(|s| s.to_be_bytes()));
        }
        out
    }

    /// The image encoded as plain PGM (`P2`), one line per row.
    pub fn to_p2(&self) -> Vec<u8> {
        let mut out = format!("P2\n{} {}\n{}\n", self.width, self.height, self.maxval);
        for row in self.pixels.chunks(self.width) {
            let line: Vec<String> = row.iter().map(u16::to_string).collect();
            out.push_str(&line.join(" "));
            out.push('\n');
        }
        out.into_bytes()
    }
}

/// Reads and parses a PGM file.
///
/// # Errors
/// [`GridError::Io`] if the file cannot be read, else as
/// [`GrayImage::parse_pgm`].
pub fn read_pgm(path: impl AsRef<Path>) -> Result<GrayImage, GridError> {
    let path = path.as_ref();
    let bytes = fs::read(path).map_err(|source| GridError::Io {
        path: path.to_owned(),
        source,
    })?;
    GrayImage::parse_pgm(&bytes, path)
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    Binary,
    Plain,
}

struct Parser<'a> {
    bytes: &'a [u8],
    pos: usize,
    path: &'a Path,
}

fn is_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\r' | b'\n')
}

/// A short description of the input at `pos`, for error messages.
fn describe(bytes: &[u8], pos: usize) -> String {
    match bytes.get(pos) {
        None => "the end of the data".to_owned(),
        Some(b) => format!("`{}`", b.escape_ascii()),
    }
}

impl Parser<'_> {
    fn path(&self) -> PathBuf {
        self.path.to_owned()
    }

    fn peek(&self) -> Option<u8> {
        self.bytes.get(self.pos).copied()
    }

    /// Skips a comment starting at `pos` (a `#`), through the CR or LF that
    /// ends it, if any.
    fn skip_comment(&mut self) {
        while let Some(b) = self.peek() {
            self.pos += 1;
            if b == b'\n' || b == b'\r' {
                return;
            }
        }
    }

    /// Skips whitespace and comments.
    fn skip_space(&mut self) {
        while let Some(b) = self.peek() {
            if is_space(b) {
                self.pos += 1;
            } else if b == b'#' {
                self.skip_comment();
            } else {
                return;
            }
        }
    }

    /// Requires whitespace or a comment (the end of a token) at `pos`.
    fn require_separator(&self, expected: &'static str) -> Result<(), GridError> {
        match self.peek() {
            None => Err(GridError::PgmTruncatedHeader {
                path: self.path(),
                offset: self.pos,
                expected,
            }),
            Some(b) if is_space(b) || b == b'#' => Ok(()),
            Some(_) => Err(GridError::PgmSyntax {
                path: self.path(),
                offset: self.pos,
                expected: "whitespace after the number",
                found: describe(self.bytes, self.pos),
            }),
        }
    }

    /// Reads a decimal number after optional whitespace and comments.
    /// Returns it with its offset. `what` names it for errors.
    fn number(&mut self, what: &'static str) -> Result<(u64, usize), GridError> {
        self.skip_space();
        let start = self.pos;
        match self.peek() {
            None => {
                return Err(GridError::PgmTruncatedHeader {
                    path: self.path(),
                    offset: start,
                    expected: what,
                });
            }
            Some(b) if b.is_ascii_digit() => {}
            Some(_) => {
                return Err(GridError::PgmSyntax {
                    path: self.path(),
                    offset: start,
                    expected: what,
                    found: describe(self.bytes, start),
                });
            }
        }
        let mut value: u64 = 0;
        while let Some(b) = self.peek().filter(u8::is_ascii_digit) {
            value = value
                .checked_mul(10)
                .and_then(|v| v.checked_add(u64::from(b - b'0')))
                .ok_or_else(|| GridError::PgmSyntax {
                    path: self.path(),
                    offset: start,
                    expected: what,
                    found: "a number that overflows 64 bits".to_owned(),
                })?;
            self.pos += 1;
        }
        Ok((value, start))
    }

    fn image(mut self) -> Result<GrayImage, GridError> {
        let kind = self.magic()?;
        self.require_separator("the width")?;
        let (width, width_at) = self.number("the width (a decimal number)")?;
        self.require_separator("the height")?;
        let (height, _) = self.number("the height (a decimal number)")?;
        self.require_separator("the maxval")?;
        let (maxval, maxval_at) = self.number("the maxval (a decimal number)")?;

        if width == 0 || height == 0 {
            return Err(GridError::PgmZeroSize {
                path: self.path(),
                offset: width_at,
                width,
                height,
            });
        }
        if maxval == 0 || maxval > u64::from(u16::MAX) {
            return Err(GridError::PgmMaxval {
                path: self.path(),
                offset: maxval_at,
                maxval,
            });
        }
        let maxval = maxval as u16;
        let too_large = || GridError::TooLarge {
            path: self.path(),
            rows: height,
            cols: width,
        };
        let n = width
            .checked_mul(height)
            .filter(|&n| n <= MAX_CELLS as u64)
            .and_then(|n| usize::try_from(n).ok())
            .ok_or_else(too_large)?;
        // Both fit: their product does.
        let (width, height) = (width as usize, height as usize);

        // Exactly one whitespace character ends the header; a comment there
        // ends with its line end, which is that character.
        match self.peek() {
            None => {
                return Err(GridError::PgmTruncatedHeader {
                    path: self.path(),
                    offset: self.pos,
                    expected: "one whitespace character after the maxval",
                });
            }
            Some(b'#') => self.skip_comment(),
            Some(b) if is_space(b) => self.pos += 1,
            Some(_) => {
                return Err(GridError::PgmSyntax {
                    path: self.path(),
                    offset: self.pos,
                    expected: "whitespace after the maxval",
                    found: describe(self.bytes, self.pos),
                });
            }
        }

        let pixels = match kind {
            Kind::Binary => self.binary_raster(n, maxval)?,
            Kind::Plain => self.plain_raster(n, maxval)?,
        };
        Ok(GrayImage {
            width,
            height,
            maxval,
            pixels,
        })
    }

    fn magic(&mut self) -> Result<Kind, GridError> {
        let bad = |len: usize| GridError::PgmMagic {
            path: self.path.to_owned(),
            found: self.bytes[..len].escape_ascii().to_string(),
        };
        match self.bytes {
            [] => Err(GridError::PgmTruncatedHeader {
                path: self.path(),
                offset: 0,
                expected: "the magic number `P5` or `P2`",
            }),
            [b'P'] => Err(GridError::PgmTruncatedHeader {
                path: self.path(),
                offset: 1,
                expected: "the rest of the magic number `P5` or `P2`",
            }),
            [b'P', b'5', ..] => {
                self.pos = 2;
                Ok(Kind::Binary)
            }
            [b'P', b'2', ..] => {
                self.pos = 2;
                Ok(Kind::Plain)
            }
            [_] => Err(bad(1)),
            _ => Err(bad(2)),
        }
    }

    fn binary_raster(&mut self, n: usize, maxval: u16) -> Result<Vec<u16>, GridError> {
        let bytes_per = if maxval < 256 { 1 } else { 2 };
        let start = self.pos;
        let available = self.bytes.len() - start;
        let needed = n.checked_mul(bytes_per);
        let Some(needed) = needed.filter(|&k| k <= available) else {
            return Err(GridError::PgmTruncatedData {
                path: self.path(),
                offset: start,
                expected: (n as u64).saturating_mul(bytes_per as u64),
                found: available as u64,
            });
        };
        let data = &self.bytes[start..start + needed];
        let pixels: Vec<u16> = if bytes_per == 1 {
            data.iter().map(|&b| u16::from(b)).collect()
        } else {
            data.chunks_exact(2)
                .map(|p| u16::from_be_bytes([p[0], p[1]]))
                .collect()
        };
        if let Some(i) = pixels.iter().position(|&s| s > maxval) {
            return Err(GridError::PgmSample {
                path: self.path(),
                offset: start + i * bytes_per,
                sample: u64::from(pixels[i]),
                maxval,
            });
        }
        self.pos = start + needed;
        Ok(pixels)
    }

    fn plain_raster(&mut self, n: usize, maxval: u16) -> Result<Vec<u16>, GridError> {
        // Every sample but the last takes at least two bytes: never reserve
        // more than the input can fill.
        let mut pixels = Vec::with_capacity(n.min(self.bytes.len() - self.pos + 1));
        while pixels.len() < n {
            self.skip_space();
            if self.peek().is_none() {
                return Err(GridError::PgmTruncatedSamples {
                    path: self.path(),
                    offset: self.pos,
                    expected: n as u64,
                    found: pixels.len() as u64,
                });
            }
            let (sample, at) = self.number("a sample (a decimal number)")?;
            if sample > u64::from(maxval) {
                return Err(GridError::PgmSample {
                    path: self.path(),
                    offset: at,
                    sample,
                    maxval,
                });
            }
            pixels.push(sample as u16);
            match self.peek() {
                None => {}
                Some(b) if is_space(b) || b == b'#' => {}
                Some(_) => {
                    return Err(GridError::PgmSyntax {
                        path: self.path(),
                        offset: self.pos,
                        expected: "whitespace after the sample",
                        found: describe(self.bytes, self.pos),
                    });
                }
            }
        }
        Ok(pixels)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(bytes: &[u8]) -> Result<GrayImage, GridError> {
        GrayImage::parse_pgm(bytes, "<bytes>")
    }

    #[test]
    fn binary_8_bit_with_comments_everywhere() {
        let img = parse(b"P5#c1\n 3#c2\n2 # c3\n255\n\x00\x01\x02\x03\x04\xff").unwrap();
        assert_eq!((img.width(), img.height(), img.maxval()), (3, 2, 255));
        assert_eq!(img.pixels(), &[0, 1, 2, 3, 4, 255]);
        assert_eq!(img.get(1, 2), Some(255));
        assert_eq!(img.get(2, 0), None);
    }

    #[test]
    fn binary_16_bit_is_big_endian() {
        let img = parse(b"P5 2 1 65535\n\x01\x02\xff\xfe").unwrap();
        assert_eq!(img.pixels(), &[0x0102, 0xfffe]);
        assert_eq!(parse(&img.to_p5()).unwrap(), img);
    }

    #[test]
    fn comment_after_maxval_is_the_delimiter() {
        let img = parse(b"P5 1 1 255# comment\n\x07").unwrap();
        assert_eq!(img.pixels(), &[7]);
    }

    #[test]
    fn a_raster_byte_that_looks_like_whitespace_is_data() {
        let img = parse(b"P5 2 1 255\n\n\n").unwrap();
        assert_eq!(img.pixels(), &[10, 10]);
    }

    #[test]
    fn plain_with_comments_and_extra_data() {
        let img = parse(b"P2\n2 2\n300\n0 300\n# c\n17\t\r\n42 trailing junk").unwrap();
        assert_eq!((img.width(), img.height(), img.maxval()), (2, 2, 300));
        assert_eq!(img.pixels(), &[0, 300, 17, 42]);
        assert_eq!(parse(&img.to_p2()).unwrap(), img);
    }

    #[test]
    fn numbers_need_separators() {
        let err = parse(b"P5 3x3 255\n").unwrap_err();
        assert!(
            matches!(err, GridError::PgmSyntax { offset: 4, .. }),
            "{err}"
        );
        let err = parse(b"P53 3 255\n").unwrap_err();
        assert!(
            matches!(err, GridError::PgmSyntax { offset: 2, .. }),
            "{err}"
        );
        let err = parse(b"P2 2 1 9\n1 2x").unwrap_err();
        assert!(
            matches!(err, GridError::PgmSyntax { offset: 12, .. }),
            "{err}"
        );
    }

    #[test]
    fn huge_sizes_do_not_allocate() {
        let err = parse(b"P5 65536 65536 255\n").unwrap_err();
        assert!(matches!(err, GridError::TooLarge { .. }), "{err}");
        let err = parse(b"P5 60000 60000 65535\n\x00").unwrap_err();
        assert!(
            matches!(
                err,
                GridError::PgmTruncatedData {
                    expected: 7_200_000_000,
                    found: 1,
                    ..
                }
            ),
            "{err}"
        );
        let err = parse(b"P2 60000 60000 255\n1 2").unwrap_err();
        assert!(
            matches!(err, GridError::PgmTruncatedSamples { found: 2, .. }),
            "{err}"
        );
        let err = parse(b"P5 99999999999999999999999 1 255\n").unwrap_err();
        assert!(
            matches!(err, GridError::PgmSyntax { offset: 3, .. }),
            "{err}"
        );
    }

    #[test]
    fn new_checks_the_shape() {
        assert!(matches!(
            GrayImage::new(2, 2, 255, vec![0; 3]),
            Err(GridError::ImageShape { .. })
        ));
        assert!(matches!(
            GrayImage::new(0, 2, 255, vec![]),
            Err(GridError::ImageShape { .. })
        ));
        assert!(matches!(
            GrayImage::new(1, 1, 0, vec![0]),
            Err(GridError::ImageShape { .. })
        ));
        assert!(matches!(
            GrayImage::new(2, 1, 9, vec![0, 10]),
            Err(GridError::ImageSample {
                index: 1,
                sample: 10,
                maxval: 9
            })
        ));
    }
}
