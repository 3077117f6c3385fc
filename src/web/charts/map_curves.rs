//! The bifurcation curves over the regime map's canvas: each curve a line in its kind's colour
//! on a dark outline, labelled by kind, each codimension-two point a ring with its name. What
//! is drawn (points, colours, labels) is `ui::map_panel::curves`' overlay, the one `hcrg map
//! --curves` draws.

use wasm_bindgen::JsCast;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

use crate::analysis::map::MapSpec;
use crate::ui::map_panel::curves::{
    curve_label, curve_rgb, image_point, CurveOverlay, CODIM_TWO_RGB,
};

use super::map::Geom;
use super::{err, FONT};

fn rgb([r, g, b]: [u8; 3]) -> String {
    format!("rgb({r}, {g}, {b})")
}

/// Draw `o` over the map `spec` drawn at `g` on `canvas` (its transform as the map left it),
/// clipped to the image; returns the curves drawn.
pub fn draw(
    canvas: &HtmlCanvasElement,
    g: &Geom,
    spec: &MapSpec,
    o: &CurveOverlay,
) -> Result<usize, String> {
    let ctx: CanvasRenderingContext2d = canvas
        .get_context("2d")
        .map_err(err)?
        .ok_or("canvas has no 2d context")?
        .dyn_into()
        .map_err(|_| "not a 2d context".to_string())?;
    let at = |p: [f64; 2]| {
        let [x, y] = image_point(spec, p, [g.left, g.top, g.width, g.height]);
        (x, y)
    };
    ctx.save();
    ctx.begin_path();
    ctx.rect(g.left, g.top, g.width, g.height);
    ctx.clip();
    ctx.set_font(&format!("12px {FONT}"));
    ctx.set_text_align("left");
    ctx.set_text_baseline("bottom");
    for line in &o.lines {
        for (width, colour) in [(4.0, "#000".to_string()), (2.0, rgb(curve_rgb(line.kind)))] {
            ctx.begin_path();
            for (i, p) in line.points.iter().enumerate() {
                let (x, y) = at(*p);
                if i == 0 {
                    ctx.move_to(x, y);
                } else {
                    ctx.line_to(x, y);
                }
            }
            ctx.set_line_width(width);
            ctx.set_stroke_style_str(&colour);
            ctx.stroke();
        }
        if let Some(p) = line.label_at() {
            let (x, y) = at(p);
            halo_text(&ctx, &curve_label(line.kind), x + 4.0, y - 4.0);
        }
    }
    for m in &o.marks {
        let (x, y) = at(m.at);
        ctx.begin_path();
        let _ = ctx.arc(x, y, 5.0, 0.0, std::f64::consts::TAU);
        ctx.set_line_width(2.5);
        ctx.set_stroke_style_str(&rgb(CODIM_TWO_RGB));
        ctx.stroke();
        halo_text(&ctx, m.kind.name(), x + 7.0, y + 4.0);
    }
    ctx.restore();
    Ok(o.lines.len())
}

/// Text in black on a white halo, readable over any pixel colour.
fn halo_text(ctx: &CanvasRenderingContext2d, text: &str, x: f64, y: f64) {
    ctx.set_line_width(3.0);
    ctx.set_stroke_style_str("#fff");
    let _ = ctx.stroke_text(text, x, y);
    ctx.set_fill_style_str("#000");
    let _ = ctx.fill_text(text, x, y);
}
