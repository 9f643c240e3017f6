//! SVG figures (plotters' SVG backend needs no fonts): line charts, Hess's fig. 10.1 layout
//! of three orthogonal projections at one scale, and heat maps with a contour.
//! Every sheet carries a title and the conditions (boomerang, launch) under it.

use plotters::prelude::*;
use std::path::Path;

/// A figure that could not be drawn or written: the file and why.
#[derive(Debug, thiserror::Error)]
#[error("{}: cannot write the figure: {reason}", path.display())]
pub struct PlotError {
    pub path: std::path::PathBuf,
    pub reason: String,
}

/// The experiments of `validate` report errors as text.
impl From<PlotError> for String {
    fn from(e: PlotError) -> String {
        e.to_string()
    }
}

pub type PlotResult = Result<(), PlotError>;

/// Drawing on a sheet (the file is named by the caller).
type DrawResult = Result<(), String>;

/// The font for PNG output, shipped in the repository (DejaVu Sans, free licence:
/// assets/fonts/LICENSE): plotters' bitmap backend has no fonts of its own, and this keeps
/// PNG free of system font libraries.
static FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");

fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // Both backends lay text out with it (SVG only measures).
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

static ALSO_PNG: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Also write a PNG beside every SVG (`validate --png`).
pub fn set_also_png(on: bool) {
    ALSO_PNG.store(on, std::sync::atomic::Ordering::Relaxed);
}

/// Draw a sheet into a temporary file beside `p` and rename it over `p` when complete.
fn atomically(p: &Path, draw: impl FnOnce(&Path) -> DrawResult) -> PlotResult {
    crate::output::produce_atomic(p, draw, |e| e.to_string()).map_err(|reason| PlotError {
        path: p.to_path_buf(),
        reason,
    })
}

fn targets(path: &Path) -> Vec<std::path::PathBuf> {
    let mut v = vec![path.to_path_buf()];
    if ALSO_PNG.load(std::sync::atomic::Ordering::Relaxed)
        && path.extension().is_some_and(|e| e == "svg")
    {
        v.push(path.with_extension("png"));
    }
    v
}

/// Draw on an SVG or a PNG sheet, by the file's extension.
macro_rules! with_backend {
    ($path:expr, $size:expr, |$root:ident| $body:expr) => {{
        let path: &Path = $path;
        register_font();
        (|| -> DrawResult {
            match path.extension().and_then(|e| e.to_str()) {
                Some("png") => {
                    let $root = BitMapBackend::new(path, $size).into_drawing_area();
                    $body?;
                    $root.present().map_err(err)
                }
                Some("svg") => {
                    let $root = SVGBackend::new(path, $size).into_drawing_area();
                    $body?;
                    $root.present().map_err(err)
                }
                _ => Err("expected a .svg or .png file name".to_string()),
            }
        })()
    }};
}

/// Fixed palette, colour-blind friendly (Okabe–Ito).
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
    RGBColor(240, 228, 66),
];

pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
}

fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// The legend box, the same on every sheet.
fn legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    font_px: u32,
) -> DrawResult {
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", font_px))
        .draw()
        .map_err(err)
}

/// A short tick label: up to four significant digits, exponent form outside 1e-3…1e5.
fn tick(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if (1e-3..1e5).contains(&v.abs()) {
        let digits = (3 - v.abs().log10().floor() as i32).max(0) as usize;
        let t = format!("{v:.digits$}");
        if t.contains('.') {
            t.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            t
        }
    } else {
        format!("{v:.1e}")
    }
}

fn bounds(points: impl Iterator<Item = (f64, f64)>) -> (f64, f64, f64, f64) {
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for (x, y) in points {
        if x.is_finite() && y.is_finite() {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    if x0 > x1 {
        return (0.0, 1.0, 0.0, 1.0);
    }
    let pad = |a: f64, b: f64| {
        let d = (b - a).abs().max(1e-12 * a.abs().max(1.0));
        (a - 0.05 * d, b + 0.05 * d)
    };
    let (x0, x1) = pad(x0, x1);
    let (y0, y1) = pad(y0, y1);
    (x0, x1, y0, y1)
}

/// A header of a title and condition lines; returns the area below it.
fn header<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    notes: &[String],
) -> Result<DrawingArea<DB, plotters::coord::Shift>, String> {
    // Wrap the notes to the sheet's width (about 6.5 px per character at 13 px).
    let max_chars = (root.dim_in_pixel().0 as usize).saturating_sub(20) * 10 / 65;
    let mut wrapped = Vec::new();
    for n in notes {
        let mut line = String::new();
        for w in n.split(' ') {
            if !line.is_empty() && line.chars().count() + 1 + w.chars().count() > max_chars {
                wrapped.push(std::mem::take(&mut line));
            }
            if !line.is_empty() {
                line.push(' ');
            }
            line.push_str(w);
        }
        wrapped.push(line);
    }
    let notes = &wrapped;
    let h = 30 + 16 * notes.len() as u32;
    let (top, rest) = root.split_vertically(h);
    top.draw(&Text::new(
        title.to_string(),
        (10, 6),
        ("sans-serif", 20).into_font(),
    ))
    .map_err(err)?;
    for (k, n) in notes.iter().enumerate() {
        top.draw(&Text::new(
            n.clone(),
            (10, 30 + 16 * k as i32),
            ("sans-serif", 13).into_font().color(&RGBColor(60, 60, 60)),
        ))
        .map_err(err)?;
    }
    Ok(rest)
}

/// Lines on linear or logarithmic axes.
#[allow(clippy::too_many_arguments)]
pub fn lines(
    path: &Path,
    title: &str,
    notes: &[String],
    x_label: &str,
    y_label: &str,
    series: &[Series],
    log_x: bool,
    log_y: bool,
) -> PlotResult {
    for p in targets(path) {
        atomically(&p, |tmp| {
            with_backend!(tmp, (900, 560), |root| lines_on(
                &root, title, notes, x_label, y_label, series, log_x, log_y
            ))
        })?;
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn lines_on<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    notes: &[String],
    x_label: &str,
    y_label: &str,
    series: &[Series],
    log_x: bool,
    log_y: bool,
) -> DrawResult {
    root.fill(&WHITE).map_err(err)?;
    let area = header(root, title, notes)?;
    let (mut x0, mut x1, mut y0, mut y1) =
        bounds(series.iter().flat_map(|s| s.points.iter().copied()));
    let positive = |v: f64, lo: f64| if v > 0.0 { v } else { lo };
    if log_x || log_y {
        let pos: Vec<(f64, f64)> = series
            .iter()
            .flat_map(|s| s.points.iter().copied())
            .filter(|(x, y)| (!log_x || *x > 0.0) && (!log_y || *y > 0.0))
            .collect();
        let (a, b, c, d) = bounds(pos.iter().copied());
        if log_x {
            let lo = pos.iter().map(|p| p.0).fold(f64::MAX, f64::min);
            let hi = pos.iter().map(|p| p.0).fold(f64::MIN, f64::max);
            (x0, x1) = (positive(lo / 1.3, 1e-12), positive(hi * 1.3, 1.0));
        } else {
            (x0, x1) = (a, b);
        }
        if log_y {
            let lo = pos.iter().map(|p| p.1).fold(f64::MAX, f64::min);
            let hi = pos.iter().map(|p| p.1).fold(f64::MIN, f64::max);
            (y0, y1) = (positive(lo / 2.0, 1e-300), positive(hi * 2.0, 1.0));
        } else {
            (y0, y1) = (c, d);
        }
    }
    macro_rules! draw {
        ($xr:expr, $yr:expr) => {{
            let mut chart = ChartBuilder::on(&area)
                .margin(12)
                .x_label_area_size(45)
                .y_label_area_size(75)
                .build_cartesian_2d($xr, $yr)
                .map_err(err)?;
            chart
                .configure_mesh()
                .x_desc(x_label)
                .y_desc(y_label)
                .x_labels(8)
                .y_labels(8)
                .x_label_formatter(&|x| tick(*x))
                .y_label_formatter(&|y| tick(*y))
                .label_style(("sans-serif", 13))
                .draw()
                .map_err(err)?;
            for (k, s) in series.iter().enumerate() {
                let c = PALETTE[k % PALETTE.len()];
                let pts: Vec<(f64, f64)> = s
                    .points
                    .iter()
                    .copied()
                    .filter(|(x, y)| {
                        x.is_finite()
                            && y.is_finite()
                            && (!log_x || *x > 0.0)
                            && (!log_y || *y > 0.0)
                    })
                    .collect();
                let style = ShapeStyle::from(&c).stroke_width(2);
                chart
                    .draw_series(LineSeries::new(pts.clone(), style))
                    .map_err(err)?
                    .label(s.name.clone())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
                if pts.len() <= 12 {
                    chart
                        .draw_series(pts.iter().map(|p| Circle::new(*p, 3, c.filled())))
                        .map_err(err)?;
                }
            }
            legend(&mut chart, 13)?;
        }};
    }
    match (log_x, log_y) {
        (false, false) => draw!(x0..x1, y0..y1),
        (true, false) => draw!((x0..x1).log_scale(), y0..y1),
        (false, true) => draw!(x0..x1, (y0..y1).log_scale()),
        (true, true) => draw!((x0..x1).log_scale(), (y0..y1).log_scale()),
    }
    Ok(())
}

/// Hess's fig. 10.1 layout: top view (x, y), side view (x, z) below it, and the view along
/// x (y, z) beside that, all at one scale (metres per pixel equal on every axis).
pub fn projections(
    path: &Path,
    title: &str,
    notes: &[String],
    series: &[(String, Vec<[f64; 3]>)],
) -> PlotResult {
    let size = (2 * PANEL + 40, 2 * PANEL + 60 + 16 * notes.len() as u32);
    for p in targets(path) {
        atomically(&p, |tmp| {
            with_backend!(tmp, size, |root| projections_on(
                &root, title, notes, series
            ))
        })?;
    }
    Ok(())
}

const PANEL: u32 = 380;

fn projections_on<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    notes: &[String],
    series: &[(String, Vec<[f64; 3]>)],
) -> DrawResult {
    root.fill(&WHITE).map_err(err)?;
    let area = header(root, title, notes)?;
    let all = || series.iter().flat_map(|s| s.1.iter());
    let lo = |k: usize| all().map(|p| p[k]).fold(f64::MAX, f64::min);
    let hi = |k: usize| all().map(|p| p[k]).fold(f64::MIN, f64::max);
    let (lx, ly, lz) = ((lo(0), hi(0)), (lo(1), hi(1)), (lo(2).min(0.0), hi(2)));
    let span = [lx.1 - lx.0, ly.1 - ly.0, lz.1 - lz.0]
        .iter()
        .fold(1.0f64, |m, d| m.max(*d))
        * 1.1;
    let centred = |l: (f64, f64)| {
        let c = 0.5 * (l.0 + l.1);
        (c - 0.5 * span)..(c + 0.5 * span)
    };
    let z_range = lz.0 - 0.05 * span..lz.0 + 0.95 * span;
    let panels = area.split_evenly((2, 2));
    let views: [(&str, &str, usize, usize, usize); 3] = [
        ("top view", "x (m)", 0, 1, 0),
        ("side view", "x (m)", 0, 2, 2),
        ("view along x", "y (m)", 1, 2, 3),
    ];
    for (name, xl, a, b, slot) in views {
        let xr = if a == 0 { centred(lx) } else { centred(ly) };
        let yr = if b == 1 { centred(ly) } else { z_range.clone() };
        let yl = if b == 1 { "y (m)" } else { "z (m)" };
        let mut chart = ChartBuilder::on(&panels[slot])
            .caption(name, ("sans-serif", 14))
            .margin(8)
            .x_label_area_size(35)
            .y_label_area_size(45)
            .build_cartesian_2d(xr, yr)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(xl)
            .y_desc(yl)
            .label_style(("sans-serif", 11))
            .draw()
            .map_err(err)?;
        for (k, (label, pts)) in series.iter().enumerate() {
            let c = PALETTE[k % PALETTE.len()];
            let style = ShapeStyle::from(&c).stroke_width(2);
            chart
                .draw_series(LineSeries::new(pts.iter().map(|p| (p[a], p[b])), style))
                .map_err(err)?
                .label(label.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
            if let Some(p) = pts.first() {
                chart
                    .draw_series(std::iter::once(Circle::new(
                        (p[a], p[b]),
                        4,
                        BLACK.filled(),
                    )))
                    .map_err(err)?;
            }
        }
        if slot == 0 {
            legend(&mut chart, 12)?;
        }
    }
    // The free quarter states the scale.
    panels[1]
        .draw(&Text::new(
            format!("one scale on all axes: {:.1} m across each panel", span),
            (20, 40),
            ("sans-serif", 13).into_font(),
        ))
        .map_err(err)?;
    panels[1]
        .draw(&Text::new(
            "black dot: launch point".to_string(),
            (20, 60),
            ("sans-serif", 13).into_font(),
        ))
        .map_err(err)?;
    Ok(())
}

/// Sequential colour map, pale yellow (low) to dark red (high), on [lo, hi].
fn sequential(v: f64, lo: f64, hi: f64) -> RGBColor {
    let t = ((v - lo) / (hi - lo)).clamp(0.0, 1.0);
    let lerp = |a: u8, b: u8, s: f64| (a as f64 + (b as f64 - a as f64) * s) as u8;
    if t < 0.5 {
        let s = t / 0.5;
        RGBColor(lerp(255, 253, s), lerp(255, 141, s), lerp(204, 60, s))
    } else {
        let s = (t - 0.5) / 0.5;
        RGBColor(lerp(253, 128, s), lerp(141, 0, s), lerp(60, 38, s))
    }
}

/// A heat map of `values[iy][ix]` at cell centres (xs, ys), with the `level` contour
/// drawn (marching squares between cell centres, over the first `contour_rows` rows only:
/// rows above may be controls, not neighbours) and each cell's value written in it.
#[allow(clippy::too_many_arguments)]
pub fn heatmap(
    path: &Path,
    title: &str,
    notes: &[String],
    x_label: &str,
    y_label: &str,
    xs: &[f64],
    ys: &[f64],
    values: &[Vec<f64>],
    level: f64,
    value_label: &str,
    y_names: &[String],
    contour_rows: usize,
) -> PlotResult {
    for p in targets(path) {
        atomically(&p, |tmp| {
            with_backend!(tmp, (900, 620), |root| heatmap_on(
                &root,
                title,
                notes,
                x_label,
                y_label,
                xs,
                ys,
                values,
                level,
                value_label,
                y_names,
                contour_rows
            ))
        })?;
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn heatmap_on<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    notes: &[String],
    x_label: &str,
    y_label: &str,
    xs: &[f64],
    ys: &[f64],
    values: &[Vec<f64>],
    level: f64,
    value_label: &str,
    y_names: &[String],
    contour_rows: usize,
) -> DrawResult {
    root.fill(&WHITE).map_err(err)?;
    let mut notes = notes.to_vec();
    notes.push(format!(
        "colour: {value_label} (pale low, dark red high); black line: the {level} contour"
    ));
    let area = header(root, title, &notes)?;
    let edges = |v: &[f64]| -> Vec<f64> {
        let n = v.len();
        let mut e = Vec::with_capacity(n + 1);
        e.push(if n > 1 {
            v[0] - 0.5 * (v[1] - v[0])
        } else {
            v[0] - 0.5
        });
        for k in 0..n.saturating_sub(1) {
            e.push(0.5 * (v[k] + v[k + 1]));
        }
        e.push(if n > 1 {
            v[n - 1] + 0.5 * (v[n - 1] - v[n - 2])
        } else {
            v[0] + 0.5
        });
        e
    };
    let (ex, ey) = (edges(xs), edges(ys));
    let finite: Vec<f64> = values
        .iter()
        .flatten()
        .copied()
        .filter(|v| v.is_finite())
        .collect();
    let lo = finite.iter().copied().fold(f64::MAX, f64::min).min(level);
    let hi = finite.iter().copied().fold(f64::MIN, f64::max).max(level);
    let mut chart = ChartBuilder::on(&area)
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(if y_names.is_empty() { 80 } else { 110 })
        .build_cartesian_2d(ex[0]..ex[ex.len() - 1], ey[0]..ey[ey.len() - 1])
        .map_err(err)?;
    let name_of = |y: &f64| -> String {
        let k = y.round();
        if !y_names.is_empty() && (y - k).abs() < 1e-6 && k >= 0.0 && (k as usize) < y_names.len() {
            y_names[k as usize].clone()
        } else if y_names.is_empty() {
            let t = format!("{y:.3}");
            t.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            String::new()
        }
    };
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .x_labels(xs.len().max(2) * 2)
        .y_labels(if y_names.is_empty() {
            10
        } else {
            4 * y_names.len() + 1
        })
        .y_label_formatter(&name_of)
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(err)?;
    for (iy, row) in values.iter().enumerate() {
        for (ix, v) in row.iter().enumerate() {
            let c = if v.is_finite() {
                sequential(*v, lo, hi)
            } else {
                RGBColor(200, 200, 200)
            };
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(ex[ix], ey[iy]), (ex[ix + 1], ey[iy + 1])],
                    c.filled(),
                )))
                .map_err(err)?;
            chart
                .draw_series(std::iter::once(Text::new(
                    format!("{v:.3}"),
                    (xs[ix], ys[iy]),
                    ("sans-serif", 12)
                        .into_font()
                        .color(if (v - lo) / (hi - lo) > 0.6 {
                            &WHITE
                        } else {
                            &BLACK
                        }),
                )))
                .map_err(err)?;
        }
    }
    let segs = contour_segments(xs, ys, values, level, contour_rows);
    for s in segs {
        chart
            .draw_series(std::iter::once(PathElement::new(s, BLACK.stroke_width(3))))
            .map_err(err)?;
    }
    Ok(())
}

/// The `level` contour of `values[iy][ix]` at cell centres (xs, ys) by marching squares,
/// over the first `rows` rows: line segments.
fn contour_segments(
    xs: &[f64],
    ys: &[f64],
    values: &[Vec<f64>],
    level: f64,
    rows: usize,
) -> Vec<Vec<(f64, f64)>> {
    let mut segs = Vec::new();
    for iy in 0..ys.len().min(rows).saturating_sub(1) {
        for ix in 0..xs.len().saturating_sub(1) {
            let corner = [
                (xs[ix], ys[iy], values[iy][ix]),
                (xs[ix + 1], ys[iy], values[iy][ix + 1]),
                (xs[ix + 1], ys[iy + 1], values[iy + 1][ix + 1]),
                (xs[ix], ys[iy + 1], values[iy + 1][ix]),
            ];
            let mut cross = Vec::new();
            for k in 0..4 {
                let (a, b) = (corner[k], corner[(k + 1) % 4]);
                if (a.2 - level) * (b.2 - level) < 0.0 {
                    let s = (level - a.2) / (b.2 - a.2);
                    cross.push((a.0 + s * (b.0 - a.0), a.1 + s * (b.1 - a.1)));
                }
            }
            if cross.len() >= 2 {
                segs.push(vec![cross[0], cross[1]]);
                if cross.len() == 4 {
                    segs.push(vec![cross[2], cross[3]]);
                }
            }
        }
    }
    segs
}

/// A sheet of line charts sharing the x axis quantity: `panels` = (y label, series).
pub fn sheet(
    path: &Path,
    title: &str,
    notes: &[String],
    x_label: &str,
    panels: &[(String, Vec<Series>)],
) -> PlotResult {
    let rows = panels.len().div_ceil(2) as u32;
    let size = (1100, 60 + 16 * notes.len() as u32 + 300 * rows);
    for p in targets(path) {
        atomically(&p, |tmp| {
            with_backend!(tmp, size, |root| sheet_on(
                &root, title, notes, x_label, panels
            ))
        })?;
    }
    Ok(())
}

fn sheet_on<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    notes: &[String],
    x_label: &str,
    panels: &[(String, Vec<Series>)],
) -> DrawResult {
    root.fill(&WHITE).map_err(err)?;
    let area = header(root, title, notes)?;
    let cells = area.split_evenly((panels.len().div_ceil(2), 2));
    for ((y_label, series), cell) in panels.iter().zip(cells.iter()) {
        let (x0, x1, y0, y1) = bounds(series.iter().flat_map(|s| s.points.iter().copied()));
        let mut chart = ChartBuilder::on(cell)
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label.as_str())
            .label_style(("sans-serif", 12))
            .draw()
            .map_err(err)?;
        for (k, s) in series.iter().enumerate() {
            // An empty series keeps its colour slot, so that a model has one colour.
            if s.points.is_empty() {
                continue;
            }
            let style = ShapeStyle::from(&PALETTE[k % PALETTE.len()]).stroke_width(2);
            chart
                .draw_series(LineSeries::new(
                    s.points
                        .iter()
                        .copied()
                        .filter(|p| p.0.is_finite() && p.1.is_finite()),
                    style,
                ))
                .map_err(err)?
                .label(s.name.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        }
        legend(&mut chart, 11)?;
    }
    Ok(())
}
