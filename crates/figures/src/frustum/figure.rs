//! The two-panel figure: its scenes, size and title, each panel's head
//! line and the split into the 3D view and the top view.

use super::scene::{contrasting_views, FrustumScene};
use super::{IN, OUT};
use crate::error::FigureError;
use crate::render::{label, outputs, Draw, Target};
use mobipick::Scenario;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

/// Circles one panel draws: eight vertices and the camera in the 3D view,
/// four corner markers and the camera in the top view.
pub const CIRCLES_PER_PANEL: usize = 8 + 1 + 4 + 1;

/// The figure: one column per scene (the paper has two), each with a 3D
/// view above and a top view below.
#[derive(Clone, Debug)]
pub struct FrustumFigure {
    scenes: Vec<FrustumScene>,
    title: Option<String>,
}

const PANEL_W: u32 = 660;
const HEAD_H: u32 = 56;
const VIEW3D_H: u32 = 440;
const TOP_H: u32 = 440;
const TITLE_H: u32 = 44;

impl FrustumFigure {
    /// A figure of one to four scenes, side by side (checked: every
    /// coordinate finite).
    pub fn new(
        scenes: Vec<FrustumScene>,
        title: Option<String>,
    ) -> Result<FrustumFigure, FigureError> {
        if scenes.is_empty() || scenes.len() > 4 {
            return Err(FigureError::Invalid(format!("1 to 4 scenes, not {}", scenes.len())));
        }
        for s in &scenes {
            s.obb.validate()?;
            let finite = [s.base.x, s.base.y, s.base.theta, s.table_height, s.distance]
                .iter()
                .all(|v| v.is_finite())
                && s.table_corners.iter().chain(&s.frustum.corners()).all(|v| v.is_finite())
                && s.arm_mount.is_finite();
            if !finite {
                return Err(FigureError::Invalid(format!("scene of `{}`: not finite", s.object)));
            }
        }
        Ok(FrustumFigure { scenes, title })
    }

    /// The paper's figure for `object` of `sc`: left a view that sees it
    /// fully, right one that does not (see [`contrasting_views`]).
    pub fn paper(sc: &Scenario, object: &str) -> Result<FrustumFigure, FigureError> {
        let [a, b] = contrasting_views(sc, object)?;
        let scenes = vec![
            FrustumScene::new(sc, object, a.0, a.1)?,
            FrustumScene::new(sc, object, b.0, b.1)?,
        ];
        let title = format!(
            "Visibility check of read_current_pose (trial {}): are all 8 vertices of the {object}'s bounding box inside the camera frustum?",
            sc.trial
        );
        FrustumFigure::new(scenes, Some(title))
    }

    /// The scenes.
    pub fn scenes(&self) -> &[FrustumScene] {
        &self.scenes
    }

    fn draw_scene<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        s: &FrustumScene,
        target: Target,
    ) -> Result<(), FigureError> {
        let (head, rest) = area.split_vertically(HEAD_H);
        let (view3d, top) = rest.split_vertically(VIEW3D_H);
        let n = s.vertices_inside();
        let verdict = if s.visible() {
            "all 8 vertices inside: visible, detection likely".to_string()
        } else {
            format!("{n} of 8 vertices inside: not visible, detection fails")
        };
        let colour = if s.visible() { IN } else { OUT };
        let centred = |text: String, y: i32, size: f64, c: RGBColor| {
            label(target, text, (PANEL_W as i32 / 2, y), size, c, (HPos::Center, VPos::Center))
        };
        let head_line = format!("pan {}°, lift {}°: {verdict}", s.pan, s.lift);
        head.draw(&centred(head_line, 16, 16.0, colour))?;
        let range = if s.distance <= s.d_max { "within" } else { "beyond" };
        let where_ = format!(
            "{} on {}: {:.2} m from the base ({range} d_MAX = {} m)",
            s.object, s.table, s.distance, s.d_max
        );
        head.draw(&centred(where_, 40, 13.0, RGBColor(80, 80, 80)))?;
        self.draw_3d(&view3d, s, target)?;
        self.draw_top(&top, s, target)?;
        Ok(())
    }
}

impl Draw for FrustumFigure {
    fn size(&self) -> (u32, u32) {
        let title = if self.title.is_some() { TITLE_H } else { 0 };
        (PANEL_W * self.scenes.len() as u32, title + HEAD_H + VIEW3D_H + TOP_H)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        target: Target,
    ) -> Result<(), FigureError> {
        let mut body = root.clone();
        if let Some(title) = &self.title {
            let (top, rest) = body.split_vertically(TITLE_H);
            let (w, _) = top.dim_in_pixel();
            let centre = (HPos::Center, VPos::Center);
            top.draw(&label(target, title.clone(), (w as i32 / 2, 22), 17.0, BLACK, centre))?;
            body = rest;
        }
        let panels = body.split_evenly((1, self.scenes.len()));
        for (area, s) in panels.iter().zip(&self.scenes) {
            self.draw_scene(area, s, target)?;
        }
        Ok(())
    }
}

outputs!(FrustumFigure);
