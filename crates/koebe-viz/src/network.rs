//! Networks in the plane: nodes, links, region outlines, circles and paths, with an optional
//! per-node heat map, drawn as panels side by side in one picture.

use tiny_skia::{FillRule, LineCap, LineJoin, Paint, PathBuilder, Pixmap, Stroke, Transform};

use crate::font::{draw_text, TextAnchor, TextStyle};
use crate::legend::{ink, text_height, ColorBar};
use crate::{ColorScale, Frame, Picture, Rgb, VizError};

/// A path through the network (a route), drawn as a polyline of its nodes' positions.
#[derive(Clone, Debug, PartialEq)]
pub struct NetworkPath {
    /// The positions visited, in order.
    pub points: Vec<[f64; 2]>,
    /// Stroke colour.
    pub color: Rgb,
}

/// One panel: a network drawn in its own frame, fitted to its nodes, outlines and circles.
#[derive(Clone, Debug)]
pub struct NetworkPanel<'a> {
    /// Title above the panel.
    pub title: String,
    /// Node positions, #N; a node with a non-finite coordinate is not drawn (nor its links).
    pub positions: &'a [[f64; 2]],
    /// Links, pairs of indices into `positions`.
    pub links: &'a [[u32; 2]],
    /// Closed outlines: the first is stroked (a field's boundary), the others filled as
    /// obstacles (its holes).
    pub outlines: Vec<Vec<[f64; 2]>>,
    /// Circles (centre, radius), stroked (the hole circles of a circle domain).
    pub circles: Vec<([f64; 2], f64)>,
    /// Paths drawn over the links.
    pub paths: Vec<NetworkPath>,
    /// Per-node values drawn as coloured dots with a colour bar, or plain dots when `None`.
    pub node_values: Option<(&'a [f64], ColorScale)>,
    /// Key of the path colours: (label, colour), listed under the title.
    pub key: Vec<(String, Rgb)>,
}

/// Options of [`render_network_panels`].
#[derive(Clone, Debug, PartialEq)]
pub struct NetworkOptions {
    /// Width of one panel in pixels (default 900).
    pub panel_width: u32,
    /// Height of one panel in pixels (default 700).
    pub panel_height: u32,
    /// Panels per row (default 2).
    pub columns: usize,
    /// Background colour (default white).
    pub background: Rgb,
    /// Link colour (default light grey).
    pub link_color: Rgb,
    /// Fill of the obstacle outlines (default pale blue).
    pub obstacle_color: Rgb,
}

impl Default for NetworkOptions {
    fn default() -> Self {
        Self {
            panel_width: 900,
            panel_height: 700,
            columns: 2,
            background: Rgb::hex(0xffffff),
            link_color: Rgb::hex(0xc8c8c8),
            obstacle_color: Rgb::hex(0xbcd7ee),
        }
    }
}

fn paint(color: Rgb, alpha: f32) -> Paint<'static> {
    let mut p = Paint::default();
    let mut c = color.to_skia();
    c.set_alpha(alpha);
    p.set_color(c);
    p.anti_alias = true;
    p
}

fn stroke(width: f32) -> Stroke {
    Stroke {
        width,
        line_cap: LineCap::Round,
        line_join: LineJoin::Round,
        ..Stroke::default()
    }
}

fn finite(p: [f64; 2]) -> bool {
    p[0].is_finite() && p[1].is_finite()
}

/// Draws `panels` in a grid of `options.columns` columns, each fitted to its own content (nodes,
/// outlines, circles), with its title, its path key and, for a heat map, a colour bar.
///
/// Fails with [`VizError::InvalidOption`] for no panels or zero columns, with
/// [`VizError::VertexIndex`] naming a link whose node does not exist, with [`VizError::Length`]
/// for node values of the wrong length, and with [`VizError::ImageSize`] for a picture too large.
pub fn render_network_panels(
    panels: &[NetworkPanel<'_>],
    options: &NetworkOptions,
) -> Result<Picture, VizError> {
    if panels.is_empty() || options.columns == 0 {
        return Err(VizError::InvalidOption {
            name: "panels",
            reason: "at least one panel and one column are needed".into(),
        });
    }
    for panel in panels {
        let n = panel.positions.len();
        if let Some((face, l)) = panel
            .links
            .iter()
            .enumerate()
            .find(|(_, l)| l[0] as usize >= n || l[1] as usize >= n)
        {
            return Err(VizError::VertexIndex {
                face,
                vertex: l[0].max(l[1]),
                vertex_count: n,
            });
        }
        if let Some((values, _)) = &panel.node_values {
            if values.len() != n {
                return Err(VizError::Length {
                    what: "node values",
                    expected: n,
                    got: values.len(),
                });
            }
        }
    }
    let columns = options.columns.min(panels.len());
    let rows = panels.len().div_ceil(columns);
    let (pw, ph) = (options.panel_width, options.panel_height);
    let mut pixmap = Picture::blank(pw * columns as u32, ph * rows as u32)?;
    pixmap.fill(options.background.to_skia());
    let mut frames = Vec::with_capacity(panels.len());
    for (k, panel) in panels.iter().enumerate() {
        let x0 = (k % columns) as f32 * pw as f32;
        let y0 = (k / columns) as f32 * ph as f32;
        frames.push(draw_panel(&mut pixmap, panel, options, x0, y0));
    }
    Ok(Picture::new(pixmap, frames))
}

fn draw_panel(
    pixmap: &mut Pixmap,
    panel: &NetworkPanel<'_>,
    options: &NetworkOptions,
    x0: f32,
    y0: f32,
) -> Frame {
    let (pw, ph) = (options.panel_width, options.panel_height);
    let ink = ink(options.background);
    let text_h = text_height(pw, ph);
    let style = |height: f32, color: Rgb, anchor: TextAnchor| TextStyle {
        height,
        color,
        anchor,
        rotate_deg: 0.0,
    };
    let mut top = y0 + text_h * 0.8;
    if !panel.title.is_empty() {
        top += text_h * 1.3;
        draw_text(
            pixmap,
            &panel.title,
            x0 + 0.5 * pw as f32,
            top,
            style(text_h * 1.3, ink, TextAnchor::Centre),
        );
    }
    if !panel.key.is_empty() {
        top += text_h * 1.8;
        let mut x = x0 + text_h;
        for (label, color) in &panel.key {
            let mut pb = PathBuilder::new();
            pb.move_to(x, top - 0.4 * text_h);
            pb.line_to(x + 2.0 * text_h, top - 0.4 * text_h);
            if let Some(path) = pb.finish() {
                pixmap.stroke_path(
                    &path,
                    &paint(*color, 1.0),
                    &stroke(3.0),
                    Transform::identity(),
                    None,
                );
            }
            x += 2.5 * text_h;
            draw_text(pixmap, label, x, top, style(text_h, ink, TextAnchor::Left));
            x += crate::font::text_width(label, text_h) + 1.5 * text_h;
        }
    }
    let bar = panel
        .node_values
        .as_ref()
        .map(|(_, scale)| ColorBar::new(scale, pw, ph));
    let margin = text_h;
    let right = x0 + pw as f32 - margin - bar.as_ref().map_or(0.0, |b| b.width() + margin);
    let area = [
        f64::from(x0 + margin),
        f64::from(top + margin),
        f64::from(right),
        f64::from(y0 + ph as f32 - margin),
    ];
    let mut min = [f64::INFINITY; 2];
    let mut max = [f64::NEG_INFINITY; 2];
    let mut grow = |p: [f64; 2], r: f64| {
        if finite(p) && r.is_finite() {
            for c in 0..2 {
                min[c] = min[c].min(p[c] - r);
                max[c] = max[c].max(p[c] + r);
            }
        }
    };
    panel.positions.iter().for_each(|&p| grow(p, 0.0));
    panel.outlines.iter().flatten().for_each(|&p| grow(p, 0.0));
    panel.circles.iter().for_each(|&(c, r)| grow(c, r));
    if !min[0].is_finite() {
        min = [0.0; 2];
        max = [1.0; 2];
    }
    let frame = Frame::fit_planar(min, max, area);
    let at = |p: [f64; 2]| {
        let q = frame.to_pixel_2d(p);
        (q[0] as f32, q[1] as f32)
    };

    // Obstacles filled, the outer outline stroked.
    for (k, ring) in panel.outlines.iter().enumerate() {
        let pts: Vec<[f64; 2]> = ring.iter().copied().filter(|&p| finite(p)).collect();
        let mut pb = PathBuilder::new();
        frame.push_polyline(&mut pb, &pts);
        pb.close();
        if let Some(path) = pb.finish() {
            if k > 0 {
                let fill = paint(options.obstacle_color, 1.0);
                pixmap.fill_path(&path, &fill, FillRule::Winding, Transform::identity(), None);
            }
            pixmap.stroke_path(
                &path,
                &paint(ink, 1.0),
                &stroke(1.5),
                Transform::identity(),
                None,
            );
        }
    }
    // Links.
    let mut pb = PathBuilder::new();
    for l in panel.links {
        let (a, b) = (
            panel.positions[l[0] as usize],
            panel.positions[l[1] as usize],
        );
        if finite(a) && finite(b) {
            let (p, q) = (at(a), at(b));
            pb.move_to(p.0, p.1);
            pb.line_to(q.0, q.1);
        }
    }
    if let Some(path) = pb.finish() {
        pixmap.stroke_path(
            &path,
            &paint(options.link_color, 1.0),
            &stroke(0.6),
            Transform::identity(),
            None,
        );
    }
    // Circles.
    for &(c, r) in &panel.circles {
        if finite(c) && r.is_finite() && r > 0.0 {
            let p = at(c);
            if let Some(path) = PathBuilder::from_circle(p.0, p.1, (r * frame.scale) as f32) {
                pixmap.stroke_path(
                    &path,
                    &paint(Rgb::hex(0xd62728), 1.0),
                    &stroke(1.5),
                    Transform::identity(),
                    None,
                );
            }
        }
    }
    // Nodes: coloured by value, larger, for a heat map; small dark dots otherwise.
    let count = panel
        .positions
        .iter()
        .filter(|&&p| finite(p))
        .count()
        .max(1);
    let dot = ((frame.scale * (max[0] - min[0]).max(max[1] - min[1]) / (count as f64).sqrt())
        * 0.22)
        .clamp(0.8, 4.0) as f32;
    match &panel.node_values {
        Some((values, scale)) => {
            let mut order: Vec<usize> = (0..panel.positions.len()).collect();
            // Hot nodes drawn last, on top.
            order.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
            for v in order {
                let p = panel.positions[v];
                if finite(p) && values[v].is_finite() {
                    let q = at(p);
                    if let Some(path) = PathBuilder::from_circle(q.0, q.1, dot * 1.6) {
                        let fill = paint(scale.color(values[v]), 1.0);
                        pixmap.fill_path(
                            &path,
                            &fill,
                            FillRule::Winding,
                            Transform::identity(),
                            None,
                        );
                    }
                }
            }
        }
        None => {
            let mut pb = PathBuilder::new();
            for &p in panel.positions.iter().filter(|&&p| finite(p)) {
                let q = at(p);
                pb.push_circle(q.0, q.1, dot * 0.8);
            }
            if let Some(path) = pb.finish() {
                pixmap.fill_path(
                    &path,
                    &paint(Rgb::hex(0x555555), 1.0),
                    FillRule::Winding,
                    Transform::identity(),
                    None,
                );
            }
        }
    }
    // Paths on top.
    for path in &panel.paths {
        let pts: Vec<[f64; 2]> = path.points.iter().copied().filter(|&p| finite(p)).collect();
        if pts.len() < 2 {
            continue;
        }
        let mut pb = PathBuilder::new();
        frame.push_polyline(&mut pb, &pts);
        if let Some(p) = pb.finish() {
            pixmap.stroke_path(
                &p,
                &paint(path.color, 0.9),
                &stroke(2.2),
                Transform::identity(),
                None,
            );
        }
        let end = at(pts[pts.len() - 1]);
        if let Some(c) = PathBuilder::from_circle(end.0, end.1, 3.5) {
            pixmap.fill_path(
                &c,
                &paint(path.color, 1.0),
                FillRule::Winding,
                Transform::identity(),
                None,
            );
        }
    }
    if let Some(bar) = bar {
        bar.draw(
            pixmap,
            right + margin,
            area[1] as f32 + text_h,
            area[3] as f32 - text_h,
            ink,
        );
    }
    frame
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Colormap;

    #[test]
    fn panels_draw_nodes_links_obstacles_and_heat() {
        let positions = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let links = [[0, 1], [1, 2], [2, 3], [3, 0]];
        let values = [0.0, 1.0, 2.0, 3.0];
        let plain = NetworkPanel {
            title: "network".into(),
            positions: &positions,
            links: &links,
            outlines: vec![
                vec![[-0.5, -0.5], [1.5, -0.5], [1.5, 1.5], [-0.5, 1.5]],
                vec![[0.3, 0.3], [0.7, 0.3], [0.7, 0.7], [0.3, 0.7]],
            ],
            circles: vec![],
            paths: vec![NetworkPath {
                points: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]],
                color: Rgb::hex(0x00aa00),
            }],
            node_values: None,
            key: vec![("ROUTE".into(), Rgb::hex(0x00aa00))],
        };
        let mut heat = plain.clone();
        heat.node_values = Some((
            &values,
            ColorScale::new(Colormap::Viridis, 0.0, 3.0, "LOAD"),
        ));
        let options = NetworkOptions {
            panel_width: 300,
            panel_height: 240,
            ..NetworkOptions::default()
        };
        let picture = render_network_panels(&[plain, heat], &options).unwrap();
        assert_eq!((picture.width(), picture.height()), (600, 240));
        // The obstacle's centre is filled with the obstacle colour in the first panel.
        let f = picture.frames()[0];
        let c = f.to_pixel_2d([0.5, 0.5]);
        let px = picture.pixel(c[0] as u32, c[1] as u32).unwrap();
        let o = options.obstacle_color;
        assert_eq!([px[0], px[1], px[2]], [o.r, o.g, o.b]);
        // The path's colour appears along its first leg.
        let m = f.to_pixel_2d([0.5, 0.0]);
        let px = picture.pixel(m[0] as u32, m[1].round() as u32).unwrap();
        assert!(px[1] > 120 && px[0] < 100, "{px:?}");
        // The hottest node of the second panel has the top colour of the scale.
        let g = picture.frames()[1];
        let h = g.to_pixel_2d([0.0, 1.0]);
        let px = picture.pixel(h[0] as u32, h[1] as u32).unwrap();
        let top = Colormap::Viridis.eval(1.0);
        assert!(
            (i32::from(px[0]) - i32::from(top.r)).abs() < 8,
            "{px:?} {top:?}"
        );
        let bad = [[0u32, 9u32]];
        let broken = NetworkPanel {
            links: &bad,
            ..picture_panel(&positions)
        };
        assert!(matches!(
            render_network_panels(&[broken], &options),
            Err(VizError::VertexIndex { vertex: 9, .. })
        ));
    }

    fn picture_panel(positions: &[[f64; 2]]) -> NetworkPanel<'_> {
        NetworkPanel {
            title: String::new(),
            positions,
            links: &[],
            outlines: vec![],
            circles: vec![],
            paths: vec![],
            node_values: None,
            key: vec![],
        }
    }
}
