use super::frame::camera;
use super::model::Model;
use super::*;
use foxglove::messages::{
    line_primitive, Color, CubePrimitive, LinePrimitive, Point3, Pose, Quaternion, SceneEntity,
    TextPrimitive, Vector3,
};
use foxglove::Encode;
use geometry::Vec3;
use std::path::PathBuf;

fn scratch(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("mobipick-foxglove-render-{}-{name}", std::process::id()))
}

fn pose(x: f64, y: f64, z: f64, yaw: f64) -> Option<Pose> {
    let (s, c) = (yaw / 2.0).sin_cos();
    Some(Pose {
        position: Some(Vector3 { x, y, z }),
        orientation: Some(Quaternion { x: 0.0, y: 0.0, z: s, w: c }),
    })
}

fn colour(r: f64, g: f64, b: f64, a: f64) -> Option<Color> {
    Some(Color { r, g, b, a })
}

fn cube(at: [f64; 3], size: [f64; 3], c: Option<Color>) -> CubePrimitive {
    CubePrimitive {
        pose: pose(at[0], at[1], at[2], 0.3),
        size: Some(Vector3 { x: size[0], y: size[1], z: size[2] }),
        color: c,
    }
}

fn line(points: &[[f64; 3]], c: Option<Color>, thickness: f64) -> LinePrimitive {
    LinePrimitive {
        r#type: line_primitive::Type::LineList as i32,
        pose: pose(0.0, 0.0, 0.0, 0.0),
        thickness,
        scale_invariant: true,
        points: points.iter().map(|p| Point3 { x: p[0], y: p[1], z: p[2] }).collect(),
        color: c,
        colors: Vec::new(),
        indices: Vec::new(),
    }
}

fn entity(id: &str) -> SceneEntity {
    SceneEntity { frame_id: "world".into(), id: id.into(), ..Default::default() }
}

/// A red cube and a blue line beside it.
fn cube_and_line() -> SceneUpdate {
    let mut e = entity("thing");
    e.cubes.push(cube([0.0, 0.0, 0.5], [1.0, 1.0, 1.0], colour(1.0, 0.0, 0.0, 1.0)));
    e.lines.push(line(&[[1.5, -1.0, 0.1], [1.5, 1.0, 0.1]], colour(0.0, 0.0, 1.0, 1.0), 4.0));
    e.texts.push(TextPrimitive {
        pose: pose(0.0, 0.0, 1.3, 0.0),
        billboard: true,
        font_size: 12.0,
        scale_invariant: true,
        color: colour(0.0, 0.0, 0.0, 1.0),
        text: "the cube".into(),
    });
    SceneUpdate { deletions: Vec::new(), entities: vec![e] }
}

/// A PNG's pixels: width, height, RGB bytes.
fn pixels(path: &Path) -> (u32, u32, Vec<u8>) {
    let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut r = dec.read_info().unwrap();
    let mut buf = vec![0; r.output_buffer_size().unwrap()];
    let info = r.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

fn pixel(img: &(u32, u32, Vec<u8>), (x, y): (f64, f64)) -> [u8; 3] {
    let (x, y) = (x.round() as usize, y.round() as usize);
    let k = (y * img.0 as usize + x) * 3;
    [img.2[k], img.2[k + 1], img.2[k + 2]]
}

fn projected(scene: &SceneUpdate, (w, h): (u32, u32), p: Vec3) -> (f64, f64) {
    camera(&Model::of(scene), &View::default(), w, h).0.project(p).unwrap()
}

#[test]
fn a_cube_and_a_line_render_to_a_png() {
    let scene = cube_and_line();
    let out = scratch("cube.png");
    draw_scene(&scene, &out, 400, 300).unwrap();
    let img = pixels(&out);
    assert_eq!((img.0, img.1), (400, 300));
    let [r, g, b] = pixel(&img, projected(&scene, (400, 300), Vec3::new(0.0, 0.0, 0.5)));
    assert!(r > 120 && g < 30 && b < 30, "the cube's red at its centre: {r} {g} {b}");
    // The line: blue somewhere near its projected middle.
    let mid = projected(&scene, (400, 300), Vec3::new(1.5, 0.0, 0.1));
    let blue = (-3..=3)
        .flat_map(|dx| (-3..=3).map(move |dy| (mid.0 + f64::from(dx), mid.1 + f64::from(dy))))
        .map(|p| pixel(&img, p))
        .any(|[r, g, b]| b > 150 && r < 90 && g < 90);
    assert!(blue, "the line's blue near {mid:?}");
    // Far from the scene: the white background or the pale floor.
    for corner in [(1.0, 1.0), (398.0, 1.0), (1.0, 298.0), (398.0, 298.0)] {
        let [r, g, b] = pixel(&img, corner);
        assert!(r > 200 && g > 200 && b > 200, "background at {corner:?}: {r} {g} {b}");
    }
    std::fs::remove_file(&out).unwrap();
}

#[test]
fn a_box_on_a_table_is_painted_over_it_and_hides_what_is_behind() {
    let mut e = entity("table");
    e.cubes.push(cube([0.0, 0.0, 0.35], [1.6, 0.8, 0.7], colour(0.9, 0.8, 0.6, 1.0)));
    // Small and at the table's far corner, where the table's middle is nearer the camera.
    e.cubes.push(cube([0.6, 0.25, 0.75], [0.1, 0.1, 0.1], colour(0.0, 0.8, 0.0, 1.0)));
    let scene = SceneUpdate { deletions: Vec::new(), entities: vec![e] };
    let cam = camera(&Model::of(&scene), &View::default(), 600, 400).0;
    // A line straight behind the table's middle, seen through it.
    let centre = Vec3::new(0.0, 0.0, 0.35);
    let behind = centre + (centre - cam.eye).normalized().unwrap().scale(3.0);
    let mut scene = scene;
    let mut l = entity("line");
    l.lines.push(line(
        &[[behind.x - 0.5, behind.y + 0.5, behind.z], [behind.x + 0.5, behind.y - 0.5, behind.z]],
        colour(0.0, 0.0, 1.0, 1.0),
        6.0,
    ));
    scene.entities.push(l);
    let out = scratch("table.png");
    draw_scene(&scene, &out, 600, 400).unwrap();
    let img = pixels(&out);
    let (w, h) = (600, 400);
    let [r, g, b] = pixel(&img, projected(&scene, (w, h), Vec3::new(0.6, 0.25, 0.8)));
    assert!(g > 100 && r < 60 && b < 60, "the box's green on top of the table: {r} {g} {b}");
    let [r, g, b] = pixel(&img, projected(&scene, (w, h), centre));
    assert!(r > 150 && b < 160, "the table hides the line behind it: {r} {g} {b}");
    std::fs::remove_file(&out).unwrap();
}

#[test]
fn svg_and_bad_requests() {
    let scene = cube_and_line();
    let out = scratch("cube.svg");
    draw_scene(&scene, &out, 400, 300).unwrap();
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(svg.contains("<polygon") && svg.contains("the cube"), "{}", &svg[..svg.len().min(300)]);
    std::fs::remove_file(&out).unwrap();
    assert!(matches!(draw_scene(&scene, &scratch("x.pdf"), 400, 300), Err(ViewError::Setting(_))));
    assert!(matches!(draw_scene(&scene, &scratch("x.png"), 0, 300), Err(ViewError::Setting(_))));
    assert!(matches!(
        draw_scene(&scene, &scratch("x.png"), MAX_SIDE, MAX_SIDE),
        Err(ViewError::Setting(_))
    ));
    let flat = View { elevation_deg: 0.0, ..View::default() };
    assert!(matches!(
        draw_scene_from(&scene, &flat, &scratch("x.png"), 40, 30),
        Err(ViewError::Setting(_))
    ));
    let top = View { elevation_deg: 90.0, ..View::default() };
    draw_scene_from(&scene, &top, &scratch("top.png"), 40, 30).unwrap();
    std::fs::remove_file(scratch("top.png")).unwrap();
    // Nothing to draw, or nonsense numbers: still a picture.
    let empty = scratch("empty.png");
    draw_scene(&SceneUpdate::default(), &empty, 64, 48).unwrap();
    let mut odd = entity("odd");
    odd.cubes.push(cube([f64::NAN, 0.0, 0.0], [1.0, 1.0, 1.0], None));
    odd.cubes.push(cube([0.0, 0.0, 0.0], [-1.0, 1.0, 1.0], None));
    odd.lines.push(line(
        &[[0.0, 0.0, 0.0], [f64::INFINITY, 1.0, 1.0], [1.0, 1.0, 1.0]],
        None,
        f64::NAN,
    ));
    draw_scene(&SceneUpdate { deletions: Vec::new(), entities: vec![odd] }, &empty, 64, 48)
        .unwrap();
    std::fs::remove_file(&empty).unwrap();
}

/// An MCAP file of `scenes` (log time in seconds, scene) on `/lab/scene`.
fn mcap_of(scenes: &[(f64, SceneUpdate)], topic: &str, schema: &str) -> Vec<u8> {
    let opts = mcap::WriteOptions::new().compression(None);
    let mut w = opts.create(std::io::Cursor::new(Vec::new())).unwrap();
    let sid = w.add_schema(schema, "protobuf", b"").unwrap();
    let ch = w.add_channel(sid, topic, "protobuf", &Default::default()).unwrap();
    for (k, (t, s)) in scenes.iter().enumerate() {
        let mut data = Vec::new();
        s.encode(&mut data).unwrap();
        let time = (t * 1e9).round() as u64;
        let header = mcap::records::MessageHeader {
            channel_id: ch,
            sequence: k as u32,
            log_time: time,
            publish_time: time,
        };
        w.write_to_known_channel(&header, &data).unwrap();
    }
    w.finish().unwrap();
    w.into_inner().into_inner()
}

fn named(id: &str) -> SceneUpdate {
    SceneUpdate { deletions: Vec::new(), entities: vec![entity(id)] }
}

#[test]
fn scene_at_picks_the_last_message_at_or_before_the_time() {
    let bytes = mcap_of(
        &[(1.0, named("first")), (3.0, named("second"))],
        "/lab/scene",
        "foxglove.SceneUpdate",
    );
    let id = |at| scene_at(&bytes, at).unwrap().entities[0].id.clone();
    assert_eq!(id(Some(1.0)), "first");
    assert_eq!(id(Some(2.999)), "first");
    assert_eq!(id(Some(3.0)), "second");
    assert_eq!(id(Some(100.0)), "second");
    assert_eq!(id(None), "second");
    let early = scene_at(&bytes, Some(0.5)).unwrap_err().to_string();
    assert!(
        early.contains("at or before 0.5 s") && early.contains("first of 2 is at 1 s"),
        "{early}"
    );
    assert!(matches!(scene_at(&bytes, Some(f64::NAN)), Err(ViewError::Setting(_))));
}

#[test]
fn scene_at_on_bad_bytes_is_an_error() {
    let good = mcap_of(&[(1.0, named("a"))], "/lab/scene", "foxglove.SceneUpdate");
    for bad in [&b""[..], b"not an mcap file at all", &good[..good.len() / 2], &good[..8]] {
        assert!(matches!(scene_at(bad, None), Err(ViewError::Scene(_))));
    }
    let other = mcap_of(&[(1.0, named("a"))], "/elsewhere", "foxglove.SceneUpdate");
    let e = scene_at(&other, None).unwrap_err().to_string();
    assert!(e.contains("no /lab/scene messages") && e.contains("/elsewhere"), "{e}");
    let wrong = mcap_of(&[(1.0, named("a"))], "/lab/scene", "foxglove.Log");
    assert!(scene_at(&wrong, None)
        .unwrap_err()
        .to_string()
        .contains("not protobuf foxglove.SceneUpdate"));
    // Garbage where a scene should be.
    let mut w = mcap::WriteOptions::new()
        .compression(None)
        .create(std::io::Cursor::new(Vec::new()))
        .unwrap();
    let sid = w.add_schema("foxglove.SceneUpdate", "protobuf", b"").unwrap();
    let ch = w.add_channel(sid, "/lab/scene", "protobuf", &Default::default()).unwrap();
    let header =
        mcap::records::MessageHeader { channel_id: ch, sequence: 1, log_time: 5, publish_time: 5 };
    w.write_to_known_channel(&header, &[0xff, 0xff, 0xff, 0x07]).unwrap();
    w.finish().unwrap();
    let garbage = w.into_inner().into_inner();
    let e = scene_at(&garbage, None).unwrap_err().to_string();
    assert!(e.contains("is not a foxglove.SceneUpdate"), "{e}");
    let missing =
        picture(&scratch("no-such.mcap"), None, &scratch("never.png")).unwrap_err().to_string();
    assert!(missing.contains("no-such.mcap"), "{missing}");
}
