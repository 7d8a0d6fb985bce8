//! The shared canvas: style constants, text styles, and [`render`], which
//! runs a drawing into an SVG string and turns backend errors into
//! [`PlotError::Render`].

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::PlotError;

/// The whole SVG canvas, in pixel coordinates.
pub(crate) type Area<'b> = DrawingArea<SVGBackend<'b>, Shift>;

// Style.

pub(crate) const FONT: &str = "sans-serif";
// Sizes as plotters takes them: the SVG font-size is the size / 1.24.
pub(crate) const TITLE_SIZE: f64 = 26.0;
pub(crate) const DESC_SIZE: f64 = 19.0;
pub(crate) const TICK_SIZE: f64 = 16.0;
pub(crate) const LEGEND_SIZE: f64 = 17.0;
pub(crate) const SMALL_SIZE: f64 = 14.0;
pub(crate) const MARK_SIZE: f64 = 18.0;

/// Colours of paths, lines and entries: the Okabe-Ito palette, which stays
/// distinguishable with colour-vision deficiencies, without its yellow.
pub(crate) const PALETTE: [RGBColor; 7] = [
    RGBColor(0x00, 0x72, 0xB2), // blue
    RGBColor(0xD5, 0x5E, 0x00), // vermillion
    RGBColor(0x00, 0x9E, 0x73), // bluish green
    RGBColor(0xCC, 0x79, 0xA7), // reddish purple
    RGBColor(0xE6, 0x9F, 0x00), // orange
    RGBColor(0x56, 0xB4, 0xE9), // sky blue
    RGBColor(0x00, 0x00, 0x00), // black
];
pub(crate) const INK: RGBColor = RGBColor(0x1A, 0x1A, 0x1A);
pub(crate) const OBSTACLE: RGBColor = RGBColor(0x4A, 0x4A, 0x4A);
pub(crate) const FREE: RGBColor = RGBColor(0xF5, 0xF5, 0xF0);
pub(crate) const MAP_BORDER: RGBColor = RGBColor(0x9A, 0x9A, 0x9A);
pub(crate) const GRID_LINE: RGBColor = RGBColor(0xDD, 0xDD, 0xDD);
pub(crate) const EVENT: RGBColor = RGBColor(0x55, 0x55, 0x55);
/// Opacity of a faint path (a previous route, say).
pub(crate) const FAINT_OPACITY: f64 = 0.4;

/// The palette colour of the `i`-th series, path or label.
pub(crate) fn palette(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

// Layout, in pixels.

pub(crate) const TITLE_H: u32 = 46;
pub(crate) const PAD: u32 = 14;
pub(crate) const X_AREA: u32 = 52;
pub(crate) const Y_AREA: u32 = 76;
pub(crate) const CHART_W: u32 = 860;
pub(crate) const CHART_PLOT_H: u32 = 520;

pub(crate) fn text_style(size: f64, color: &RGBColor, h: HPos, v: VPos) -> TextStyle<'_> {
    TextStyle::from((FONT, size).into_font())
        .color(color)
        .pos(Pos::new(h, v))
}

pub(crate) fn bold_text_style(size: f64, color: &RGBColor, h: HPos, v: VPos) -> TextStyle<'_> {
    TextStyle::from((FONT, size, FontStyle::Bold).into_font())
        .color(color)
        .pos(Pos::new(h, v))
}

/// A generous estimate of the rendered width of `text` in pixels (plotters'
/// own estimate is `0.455 × size` per byte; proportional fonts average less).
pub(crate) fn text_width(text: &str, size: f64) -> f64 {
    text.chars().count() as f64 * size * 0.5
}

pub(crate) fn to_px(p: (f64, f64)) -> (i32, i32) {
    (p.0.round() as i32, p.1.round() as i32)
}

pub(crate) fn to_f(p: (i32, i32)) -> (f64, f64) {
    (f64::from(p.0), f64::from(p.1))
}

/// A failure of the drawing backend, kept as text so that plotters' types stay
/// out of the public API.
#[derive(Debug)]
pub(crate) struct DrawError(String);

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for DrawError {
    fn from(e: DrawingAreaErrorKind<E>) -> DrawError {
        DrawError(e.to_string())
    }
}

pub(crate) type DrawResult<T = ()> = Result<T, DrawError>;

/// Draws a figure of `size` pixels with `title` centred at the top: a white
/// canvas, then `draw`. Returns the SVG text.
pub(crate) fn render(
    figure: &'static str,
    size: (u32, u32),
    title: &str,
    draw: impl FnOnce(&Area<'_>) -> DrawResult,
) -> Result<String, PlotError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        let drawn = (|| -> DrawResult {
            root.fill(&WHITE)?;
            draw_title(&root, title, size.0)?;
            draw(&root)?;
            root.present()?;
            Ok(())
        })();
        drawn.map_err(|DrawError(message)| PlotError::Render { figure, message })?;
    }
    Ok(svg)
}

fn draw_title(root: &Area<'_>, title: &str, width: u32) -> DrawResult {
    root.draw(&Text::new(
        title.to_owned(),
        (width as i32 / 2, TITLE_H as i32 / 2 + 4),
        text_style(TITLE_SIZE, &INK, HPos::Center, VPos::Center),
    ))?;
    Ok(())
}
