//! One renderer for the explorer and the headless frames: snapshot + view settings → RGBA image.
//!
//! Particles are anti-aliased discs coloured by a chosen field (viridis for one-signed fields,
//! a symmetric red–blue map for signed ones), with a colour bar, the walls, and a caption.

mod text;

use crate::case::Case;
use crate::sph::{Real, Solver};
use glam::{DMat2, DVec2};
use image::{Rgba, RgbaImage};

/// Immutable picture of a simulation at one instant: everything a frame or the UI draws.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Snapshot {
    pub time: Real,
    pub step: u64,
    /// "case · model · ε … We … β … Re …".
    pub caption: String,
    pub spacing: Real,
    pub x: Vec<DVec2>,
    pub v: Vec<DVec2>,
    pub rho: Vec<Real>,
    pub p: Vec<Real>,
    pub tau: Vec<DMat2>,
    /// The polymer stress outside the plane (τ_zz planar, τ_θθ round), for tr τ.
    pub tau_extra: Vec<Real>,
    pub walls: Vec<DVec2>,
    /// World rectangle (lower-left, upper-right) that the frame shows [m].
    pub view: (DVec2, DVec2),
    /// The axis of an axisymmetric run, as a segment across the view.
    pub axis: Option<[DVec2; 2]>,
}

impl Snapshot {
    /// The state as the frame shows it: an axisymmetric run as its whole cross-section, the
    /// simulated half r ≥ 0 and its mirror image (v_r and τ_rz reversed), with the axis marked.
    pub fn of(solver: &Solver, case: &Case) -> Self {
        let s = &solver.state;
        let view = case.view_box();
        let r0 = solver.params.spacing;
        // A wall without dummies (the pipe's, mirrors only) is drawn as a row of points on its line.
        let wall_points = |w: &crate::sph::Wall| -> Vec<DVec2> {
            if w.particles.is_empty() {
                let n = ((view.1.x - view.0.x) / r0).ceil() as usize;
                (0..=n).map(|k| DVec2::new(view.0.x + k as Real * r0, w.y)).collect()
            } else {
                w.particles.clone()
            }
        };
        let mut snapshot = Snapshot {
            time: solver.time,
            step: solver.step,
            caption: caption(case),
            spacing: r0,
            x: s.x.clone(),
            v: s.v.clone(),
            rho: s.rho.clone(),
            p: (0..s.len()).map(|i| solver.pressure(i)).collect(),
            tau: s.tau.clone(),
            tau_extra: s.tau_extra.clone(),
            walls: solver.params.walls.iter().flat_map(wall_points).collect(),
            view,
            axis: None,
        };
        if let Some(axis) = solver.params.axisymmetry {
            let n = s.len();
            snapshot.x.extend(s.x.iter().map(|&x| axis.reflect(x)));
            snapshot.v.extend(s.v.iter().map(|&v| axis.reflect(v)));
            snapshot.rho.extend_from_within(..n);
            snapshot.p.extend_from_within(..n);
            snapshot.tau.extend(s.tau.iter().map(|&t| axis.reflect_tensor(t)));
            snapshot.tau_extra.extend_from_within(..n);
            let mirrored: Vec<DVec2> = snapshot.walls.iter().map(|&x| axis.reflect(x)).collect();
            snapshot.walls.extend(mirrored);
            let (lo, hi) = view;
            snapshot.axis = Some(if axis.radial.x != 0.0 {
                [DVec2::new(0.0, lo.y), DVec2::new(0.0, hi.y)]
            } else {
                [DVec2::new(lo.x, 0.0), DVec2::new(hi.x, 0.0)]
            });
        }
        snapshot
    }
}

/// "name · model · ε = … We = … β = … Re = …".
pub fn caption(case: &Case) -> String {
    let m = case.model();
    let model = m.constitutive;
    // An axisymmetric run says so after its name.
    let name = match case.flow().axisymmetric() {
        true => format!("{} · axisymmetric", case.name()),
        false => case.name().to_string(),
    };
    let own: String = m.parameters().iter().map(|(symbol, v)| format!(" · {symbol} = {v}")).collect();
    format!("{name} · {model}{own} · Re = {}", m.re)
}

/// The field particles are coloured by.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Field {
    Speed,
    U,
    V,
    Pressure,
    Density,
    TauXx,
    TauXy,
    TauYy,
    TauTrace,
}

impl Field {
    pub const ALL: [Field; 9] = [
        Field::Speed,
        Field::U,
        Field::V,
        Field::Pressure,
        Field::Density,
        Field::TauXx,
        Field::TauXy,
        Field::TauYy,
        Field::TauTrace,
    ];

    /// Name on the command line (`--field`).
    pub fn name(self) -> &'static str {
        match self {
            Field::Speed => "speed",
            Field::U => "u",
            Field::V => "v",
            Field::Pressure => "p",
            Field::Density => "rho",
            Field::TauXx => "tau_xx",
            Field::TauXy => "tau_xy",
            Field::TauYy => "tau_yy",
            Field::TauTrace => "tr_tau",
        }
    }

    /// Label with unit, for colour bars and menus.
    pub fn label(self) -> &'static str {
        match self {
            Field::Speed => "|v| [m/s]",
            Field::U => "u [m/s]",
            Field::V => "v [m/s]",
            Field::Pressure => "p [Pa]",
            Field::Density => "ρ [kg/m³]",
            Field::TauXx => "τxx [Pa]",
            Field::TauXy => "τxy [Pa]",
            Field::TauYy => "τyy [Pa]",
            Field::TauTrace => "tr τ [Pa]",
        }
    }

    pub fn parse(name: &str) -> Option<Field> {
        Field::ALL.into_iter().find(|f| f.name() == name)
    }

    pub fn value(self, s: &Snapshot, i: usize) -> Real {
        let t = s.tau[i];
        match self {
            Field::Speed => s.v[i].length(),
            Field::U => s.v[i].x,
            Field::V => s.v[i].y,
            Field::Pressure => s.p[i],
            Field::Density => s.rho[i],
            Field::TauXx => t.x_axis.x,
            Field::TauXy => t.y_axis.x,
            Field::TauYy => t.y_axis.y,
            Field::TauTrace => t.x_axis.x + t.y_axis.y + s.tau_extra.get(i).copied().unwrap_or(0.0),
        }
    }
}

/// Colour range of the field.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Range {
    /// From the field's extremes (symmetric about zero when it changes sign).
    Auto,
    Fixed(Real, Real),
}

/// What a frame shows and how large it is.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameSettings {
    pub width: u32,
    pub height: u32,
    pub field: Field,
    pub range: Range,
}

impl Default for FrameSettings {
    fn default() -> Self {
        Self { width: 1280, height: 720, field: Field::Speed, range: Range::Auto }
    }
}

const BACKGROUND: Rgba<u8> = Rgba([18, 18, 24, 255]);
const WALL: Rgba<u8> = Rgba([170, 170, 170, 255]);
const TEXT: Rgba<u8> = Rgba([235, 235, 235, 255]);
const CAPTION_H: u32 = 44;
const BAR_W: u32 = 150;

/// The colour range in use and whether the map is diverging.
pub fn resolve_range(s: &Snapshot, field: Field, range: Range) -> (Real, Real, bool) {
    let (lo, hi) = match range {
        Range::Fixed(a, b) => (a, b),
        Range::Auto => (0..s.x.len())
            .map(|i| field.value(s, i))
            .filter(|v| v.is_finite())
            .fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v))),
    };
    if !lo.is_finite() || !hi.is_finite() {
        return (0.0, 1.0, false);
    }
    let signed = lo < 0.0 && hi > 0.0;
    let (lo, hi) = if signed && range == Range::Auto {
        let m = lo.abs().max(hi.abs());
        (-m, m)
    } else {
        (lo, hi)
    };
    if hi - lo <= 1e-12 * hi.abs().max(lo.abs()).max(1e-300) {
        let pad = 0.5 * hi.abs().max(1e-12);
        (lo - pad, hi + pad, signed)
    } else {
        (lo, hi, signed)
    }
}

fn colour(t: Real, diverging: bool) -> Rgba<u8> {
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    let c = if diverging {
        colorous::RED_BLUE.eval_continuous(1.0 - t)
    } else {
        colorous::VIRIDIS.eval_continuous(t)
    };
    Rgba([c.r, c.g, c.b, 255])
}

/// Maps world coordinates to pixels (y up in the world, down in the image):
/// `p_in_image = image_from_world.apply(p_in_world)`.
#[derive(Clone, Copy, Debug)]
pub struct ImageFromWorld {
    scale: Real,
    /// World point shown at `image_origin`: the view's upper-left corner.
    world_origin: DVec2,
    image_origin: DVec2,
}

impl ImageFromWorld {
    /// Fits `view` into the rectangle (x0, y0, w, h) of the image, keeping the aspect ratio.
    pub fn fit(view: (DVec2, DVec2), x0: Real, y0: Real, w: Real, h: Real) -> Self {
        let size = view.1 - view.0;
        let scale = (w / size.x).min(h / size.y);
        let used = size * scale;
        Self {
            scale,
            world_origin: DVec2::new(view.0.x, view.1.y),
            image_origin: DVec2::new(x0 + 0.5 * (w - used.x), y0 + 0.5 * (h - used.y)),
        }
    }

    pub fn apply(&self, p: DVec2) -> DVec2 {
        self.image_origin + DVec2::new(p.x - self.world_origin.x, self.world_origin.y - p.y) * self.scale
    }

    /// Pixels per metre.
    pub fn scale(&self) -> Real {
        self.scale
    }
}

/// Renders a snapshot.
pub fn render(s: &Snapshot, settings: &FrameSettings) -> RgbaImage {
    let (w, h) = (settings.width, settings.height);
    let mut img = RgbaImage::from_pixel(w, h, BACKGROUND);
    let plot_w = w.saturating_sub(BAR_W) as Real;
    let plot_h = h.saturating_sub(CAPTION_H) as Real;
    let map = ImageFromWorld::fit(s.view, 8.0, CAPTION_H as Real + 4.0, plot_w - 16.0, plot_h - 12.0);
    let radius = (0.5 * s.spacing * map.scale()).max(0.9);
    // Particles beyond the view (a plate wider than the fitted view) stay out of the colour bar.
    let beside_bar = |p: DVec2| p.x - radius < plot_w;
    for p in s.walls.iter().map(|&x| map.apply(x)).filter(|&p| beside_bar(p)) {
        disc(&mut img, p, radius, WALL);
    }
    let (lo, hi, diverging) = resolve_range(s, settings.field, settings.range);
    for i in 0..s.x.len() {
        let p = map.apply(s.x[i]);
        if beside_bar(p) {
            let t = (settings.field.value(s, i) - lo) / (hi - lo);
            disc(&mut img, p, radius, colour(t, diverging));
        }
    }
    if let Some([a, b]) = s.axis {
        dashed_line(&mut img, map.apply(a), map.apply(b), TEXT);
    }
    let font = text::Font::default();
    let caption = format!("{} · t = {:.5} s · step {}", s.caption, s.time, s.step);
    for (k, line) in wrap(&font, 18.0, w as f32 - 20.0, &caption).iter().take(2).enumerate() {
        font.draw(&mut img, 10.0, 6.0 + 19.0 * k as Real, if k == 0 { 18.0 } else { 16.0 }, TEXT, line);
    }
    colour_bar(&mut img, &font, settings.field, lo, hi, diverging);
    img
}

fn colour_bar(img: &mut RgbaImage, font: &text::Font, field: Field, lo: Real, hi: Real, diverging: bool) {
    let (w, h) = img.dimensions();
    let x0 = w.saturating_sub(BAR_W) + 16;
    let (y0, y1) = (CAPTION_H + 40, h.saturating_sub(30).max(CAPTION_H + 41));
    font.draw(img, x0 as Real - 6.0, CAPTION_H as Real + 10.0, 16.0, TEXT, field.label());
    for y in y0..y1 {
        let t = 1.0 - (y - y0) as Real / (y1 - y0) as Real;
        let c = colour(t, diverging);
        for x in x0..(x0 + 22).min(w) {
            img.put_pixel(x, y, c);
        }
    }
    for k in 0..=4 {
        let t = k as Real / 4.0;
        let y = y1 as Real - t * (y1 - y0) as Real;
        let value = lo + t * (hi - lo);
        for x in (x0 + 22)..(x0 + 28).min(w) {
            img.put_pixel(x, y.round().clamp(0.0, h as Real - 1.0) as u32, TEXT);
        }
        font.draw(img, x0 as Real + 32.0, y - 7.0, 14.0, TEXT, &format_tick(value, lo.abs().max(hi.abs())));
    }
}

/// Breaks a "a · b · c" caption into lines no wider than `width` pixels, at the separators.
fn wrap(font: &text::Font, size: f32, width: f32, caption: &str) -> Vec<String> {
    let mut lines: Vec<String> = vec![String::new()];
    for part in caption.split(" · ") {
        let last = lines.last_mut().map(|l| l.clone()).unwrap_or_default();
        let joined = if last.is_empty() { part.to_string() } else { format!("{last} · {part}") };
        if font.width(size, &joined) <= width || last.is_empty() {
            if let Some(l) = lines.last_mut() {
                *l = joined;
            }
        } else {
            lines.push(part.to_string());
        }
    }
    lines
}

/// A colour-bar label with three significant figures of the bar's `scale` (its largest |value|),
/// so that every label of one bar has the same notation.
fn format_tick(v: Real, scale: Real) -> String {
    if scale > 0.0 && !(1e-2..1e4).contains(&scale) {
        format!("{v:.2e}")
    } else {
        let digits = (2 - scale.max(1e-2).log10().floor() as i32).clamp(0, 4) as usize;
        format!("{v:.digits$}")
    }
}

/// A thin dashed line (8 px on, 6 px off), half transparent: the axis of symmetry.
fn dashed_line(img: &mut RgbaImage, a: DVec2, b: DVec2, colour: Rgba<u8>) {
    let (w, h) = img.dimensions();
    let length = (b - a).length();
    let steps = length.ceil() as usize;
    for k in 0..steps {
        if k % 14 >= 8 {
            continue;
        }
        let p = a + (b - a) * (k as Real / length.max(1.0));
        let (x, y) = (p.x.floor(), p.y.floor());
        if x >= 0.0 && y >= 0.0 && (x as u32) < w && (y as u32) < h {
            blend(img.get_pixel_mut(x as u32, y as u32), colour, 0.6);
        }
    }
}

/// An anti-aliased filled disc (coverage from the distance to the edge).
fn disc(img: &mut RgbaImage, c: DVec2, r: Real, colour: Rgba<u8>) {
    let (w, h) = img.dimensions();
    let (x0, x1) = ((c.x - r - 1.0).floor().max(0.0) as u32, ((c.x + r + 1.0).ceil().max(0.0) as u32).min(w));
    let (y0, y1) = ((c.y - r - 1.0).floor().max(0.0) as u32, ((c.y + r + 1.0).ceil().max(0.0) as u32).min(h));
    for y in y0..y1 {
        for x in x0..x1 {
            let d = (DVec2::new(x as Real + 0.5, y as Real + 0.5) - c).length();
            let a = (r - d + 0.5).clamp(0.0, 1.0);
            if a > 0.0 {
                blend(img.get_pixel_mut(x, y), colour, a);
            }
        }
    }
}

fn blend(dst: &mut Rgba<u8>, src: Rgba<u8>, a: Real) {
    for k in 0..3 {
        dst.0[k] = (dst.0[k] as Real * (1.0 - a) + src.0[k] as Real * a).round() as u8;
    }
}

#[cfg(test)]
mod tests {
    use super::format_tick;

    #[test]
    fn the_labels_of_one_colour_bar_share_their_notation() {
        let ticks = |lo: f64, hi: f64| {
            (0..=4)
                .map(|k| format_tick(lo + k as f64 / 4.0 * (hi - lo), lo.abs().max(hi.abs())))
                .collect::<Vec<_>>()
        };
        assert_eq!(ticks(-1.92e4, 1.92e4), ["-1.92e4", "-9.60e3", "0.00e0", "9.60e3", "1.92e4"]);
        assert_eq!(ticks(0.0, 25.0), ["0.0", "6.2", "12.5", "18.8", "25.0"]);
        assert_eq!(ticks(0.0, 0.5), ["0.000", "0.125", "0.250", "0.375", "0.500"]);
        assert_eq!(ticks(0.0, 1e-3), ["0.00e0", "2.50e-4", "5.00e-4", "7.50e-4", "1.00e-3"]);
    }
}
