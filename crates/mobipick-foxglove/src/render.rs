//! Drawing a decoded scene: a perspective picture of a `SceneUpdate` (the
//! one in the README), made by the project itself so that it can be made
//! again without Foxglove.
//!
//! The camera stands south-west of the scene and above it (or where a
//! [`View`] says), looking at its middle with a 50 degree field of view,
//! as close as the picture lets it. Cubes are filled faces (back faces
//! culled, shaded by their normal, painted far to near, alpha honoured);
//! lines are strokes hidden where a face stands before them, faint under
//! the floor (a camera's frustum reaches through it); texts are labels on
//! top, moved off each other and off the small things (with a leader
//! line); all over a floor with a one-metre grid. The scene has no
//! transforms, so every frame is taken as the world.

mod camera;
mod draw;
mod frame;
mod hide;
mod labels;
mod model;
#[cfg(test)]
mod tests;

use crate::feed::Topic;
use crate::ViewError;
use foxglove::messages::SceneUpdate;
use foxglove::Decode;
use std::collections::{BTreeSet, HashMap};
use std::path::Path;

/// The size of [`picture`]'s picture, pixels.
pub const PICTURE_SIZE: (u32, u32) = (1200, 800);
/// Largest side of a picture, pixels.
pub const MAX_SIDE: u32 = 8192;
/// Largest area of a picture, pixels (a PNG's buffer takes three bytes a pixel).
pub const MAX_PIXELS: u64 = 40_000_000;
/// The schema the scene's channel must carry.
const SCENE_SCHEMA: &str = "foxglove.SceneUpdate";

/// Where a picture's camera looks from; its distance and aim follow
/// from the scene's extent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// The camera's bearing from the scene's middle, degrees
    /// counter-clockwise from +x (225: from the south-west).
    pub azimuth_deg: f64,
    /// Its height above the horizon, degrees (5 to 90).
    pub elevation_deg: f64,
    /// The vertical field of view, degrees (10 to 120).
    pub fov_deg: f64,
}

impl Default for View {
    fn default() -> View {
        View { azimuth_deg: 225.0, elevation_deg: 45.0, fov_deg: 50.0 }
    }
}

/// Draw `scene` in perspective from the south-west to `out`, PNG or SVG by
/// its extension.
pub fn draw_scene(
    scene: &SceneUpdate,
    out: &Path,
    width: u32,
    height: u32,
) -> Result<(), ViewError> {
    draw_scene_from(scene, &View::default(), out, width, height)
}

/// Draw `scene` in perspective from `view` to `out`, PNG or SVG by its
/// extension.
pub fn draw_scene_from(
    scene: &SceneUpdate,
    view: &View,
    out: &Path,
    width: u32,
    height: u32,
) -> Result<(), ViewError> {
    let area = u64::from(width) * u64::from(height);
    if width == 0 || height == 0 || width > MAX_SIDE || height > MAX_SIDE || area > MAX_PIXELS {
        return Err(ViewError::Setting(format!(
            "a picture of {width} x {height} pixels: each side must be 1 to {MAX_SIDE}, the area at most {MAX_PIXELS}"
        )));
    }
    let ok = view.azimuth_deg.is_finite()
        && (5.0..=90.0).contains(&view.elevation_deg)
        && (10.0..=120.0).contains(&view.fov_deg);
    if !ok {
        return Err(ViewError::Setting(format!(
            "the view {view:?}: elevation 5 to 90 degrees, field of view 10 to 120"
        )));
    }
    let ext = out.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let svg = match ext.as_deref() {
        Some("svg") => true,
        Some("png") => false,
        _ => {
            return Err(ViewError::Setting(format!("{}: a picture is .png or .svg", out.display())))
        }
    };
    let frame = frame::Frame::new(&model::Model::of(scene), view, width, height);
    let bytes = if svg { draw::svg(&frame).map(String::into_bytes) } else { draw::png(&frame) }
        .map_err(|e| ViewError::Scene(format!("{}: {e}", out.display())))?;
    std::fs::write(out, bytes)
        .map_err(|e| ViewError::Scene(format!("writing {}: {e}", out.display())))
}

/// The scene recorded in an MCAP file's bytes: the last `/lab/scene`
/// message logged at or before `at` seconds (`None`: the file's last).
pub fn scene_at(mcap: &[u8], at: Option<f64>) -> Result<SceneUpdate, ViewError> {
    let scene = Topic::Scene.name();
    if let Some(t) = at.filter(|t| !t.is_finite()) {
        return Err(ViewError::Setting(format!(
            "the time of the scene ({t}) is not a number of seconds"
        )));
    }
    // The writer's rounding of seconds to nanoseconds, so that a line's
    // time finds the messages written at it.
    let limit = at.map(|t| (t * 1e9).round() as i128);
    let bad = |e: mcap::McapError| ViewError::Scene(format!("not a readable MCAP file: {e}"));
    let stream = mcap::read::RawMessageStream::new(mcap).map_err(bad)?;
    let mut stream = stream;
    let mut is_scene: HashMap<u16, bool> = HashMap::new();
    let mut topics = BTreeSet::new();
    let (mut seen, mut first) = (0usize, None::<u64>);
    let mut best: Option<(u64, Vec<u8>)> = None;
    while let Some(m) = stream.next() {
        let m = m.map_err(bad)?;
        let id = m.header.channel_id;
        let here = match is_scene.get(&id) {
            Some(&k) => k,
            None => {
                let Some(ch) = stream.get_channel(id) else {
                    return Err(ViewError::Scene(format!(
                        "a message on channel {id}, which the file never declares"
                    )));
                };
                topics.insert(ch.topic.clone());
                let k = ch.topic == scene;
                if k {
                    let schema = ch.schema.as_ref().map_or("no schema", |s| s.name.as_str());
                    if schema != SCENE_SCHEMA || ch.message_encoding != "protobuf" {
                        return Err(ViewError::Scene(format!(
                            "{scene} holds {} messages of {schema}, not protobuf {SCENE_SCHEMA}",
                            ch.message_encoding
                        )));
                    }
                }
                is_scene.insert(id, k);
                k
            }
        };
        if !here {
            continue;
        }
        let t = m.header.log_time;
        seen += 1;
        first = Some(first.map_or(t, |f| f.min(t)));
        // Ties go to the later message in the file: the latest word.
        if limit.is_none_or(|l| i128::from(t) <= l) && best.as_ref().is_none_or(|(b, _)| t >= *b) {
            best = Some((t, m.data.into_owned()));
        }
    }
    let secs = |ns: u64| ns as f64 / 1e9;
    let Some((t, data)) = best else {
        return Err(ViewError::Scene(match (first, at) {
            (Some(f), Some(a)) => format!(
                "no {scene} message at or before {a} s (the first of {seen} is at {} s)",
                secs(f)
            ),
            _ => {
                let list: Vec<&str> = topics.iter().map(String::as_str).collect();
                format!(
                    "no {scene} messages (the topics with messages: {})",
                    if list.is_empty() { "none".into() } else { list.join(", ") }
                )
            }
        }));
    };
    SceneUpdate::decode(&data[..]).map_err(|e| {
        ViewError::Scene(format!(
            "the {scene} message at {} s is not a {SCENE_SCHEMA}: {e}",
            secs(t)
        ))
    })
}

/// Draw the scene of the MCAP file at `mcap_path` at `at` seconds (see
/// [`scene_at`]) to `out`, [`PICTURE_SIZE`], PNG or SVG by its extension.
pub fn picture(mcap_path: &Path, at: Option<f64>, out: &Path) -> Result<(), ViewError> {
    let bytes = std::fs::read(mcap_path)
        .map_err(|e| ViewError::Scene(format!("reading {}: {e}", mcap_path.display())))?;
    let scene = scene_at(&bytes, at).map_err(|e| match e {
        ViewError::Scene(m) => ViewError::Scene(format!("{}: {m}", mcap_path.display())),
        e => e,
    })?;
    draw_scene(&scene, out, PICTURE_SIZE.0, PICTURE_SIZE.1)
}
