"""Check a Mobipick run's MCAP with code that is not ours.

Usage: scene_check.py RUN.mcap EXPECTED.json

Reads the file with PyPI's `mcap`, decodes the well-known channels with
Foxglove's published protobuf classes (`foxglove-schemas-protobuf`), and
checks the scene against what the scenario says (EXPECTED.json, written by
the Rust test from the parsed scenario):

- the channels' schema names and encodings are Foxglove's, and the schema
  each carries describes the same fields as the published one;
- the file's checksums hold, and every `/lab/scene`, `/tf` and
  `/actor/log` message decodes;
- every scene message is a full snapshot (a delete-all first) and draws
  each table as a cube at the table's centre, half its height up, turned
  by its heading, of its depth x width x height (1 mm, 0.1 degree);
- the first scene message draws each object's `true` cube at its pose on
  its table, standing on the top, of its size (1 mm, 0.1 degree);
- every perception's frustum opens by the camera's horizontal and vertical
  field of view (0.1 degree), measured from the drawn lines: the angle
  between the rays from the apex to the midpoints of the far face's left
  and right edges, and of its bottom and top edges; and at least one
  perception saw what it looked for.

Prints one JSON object: the counts and the failures found (`ok` when none).
"""

import json
import math
import sys

from google.protobuf import descriptor_pb2
from mcap.reader import make_reader
from foxglove_schemas_protobuf.FrameTransforms_pb2 import FrameTransforms
from foxglove_schemas_protobuf.Log_pb2 import Log
from foxglove_schemas_protobuf.SceneEntityDeletion_pb2 import SceneEntityDeletion
from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate

MM = 1e-3
DEG = 0.1
CHANNELS = {
    "/lab/scene": SceneUpdate,
    "/tf": FrameTransforms,
    "/actor/log": Log,
}
# What failed: a stable key (an entity and a quantity) to how often and
# where first, so that a table off in every scene is one finding.
failures = {}
where = [""]


def fail(key, detail=""):
    f = failures.setdefault(key, {"count": 0, "first": f"{where[0]}: {detail}"})
    f["count"] += 1


def close(what, got, want, tol):
    if not (abs(got - want) <= tol):
        fail(what, f"{got:.6f}, expected {want:.6f} (tolerance {tol})")


def angle_diff_deg(a, b):
    """The difference of two headings, radians, wrapped into degrees (-180, 180]."""
    d = math.degrees(a - b) % 360.0
    return d - 360.0 if d > 180.0 else d


def yaw_of(q, what):
    """The yaw of a quaternion, which must turn about z only."""
    n = math.sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w)
    close(f"{what} quaternion norm", n, 1.0, 1e-9)
    if abs(q.x) > 1e-9 or abs(q.y) > 1e-9:
        fail(f"{what} tilted", f"quaternion x={q.x}, y={q.y}")
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def check_cube(what, cube, centre, yaw, size):
    p = cube.pose.position
    for axis, got, want in zip("xyz", (p.x, p.y, p.z), centre):
        close(f"{what} centre {axis}", got, want, MM)
    d = angle_diff_deg(yaw_of(cube.pose.orientation, what), yaw)
    if not (abs(d) <= DEG):
        fail(f"{what} yaw", f"off by {d:.4f} degrees (tolerance {DEG})")
    s = cube.size
    for axis, got, want in zip("xyz", (s.x, s.y, s.z), size):
        close(f"{what} size {axis}", got, want, MM)


def sub(a, b):
    return (a.x - b.x, a.y - b.y, a.z - b.z)


def mid(a, b):
    return ((a.x + b.x) / 2.0, (a.y + b.y) / 2.0, (a.z + b.z) / 2.0)


def norm(v):
    return math.sqrt(sum(c * c for c in v))


def angle_deg(u, v):
    c = sum(a * b for a, b in zip(u, v)) / (norm(u) * norm(v))
    return math.degrees(math.acos(max(-1.0, min(1.0, c))))


def same_point(a, b):
    return norm(sub(a, b)) <= MM


def check_frustum(what, entity, hfov, vfov):
    """The opening angles of a frustum drawn as a line list: the near face's
    four edges, the far face's four edges, then the four rays from the apex
    to the far corners (corners around the face: -x-y, +x-y, +x+y, -x+y in
    the camera frame, x to the right)."""
    if len(entity.lines) != 1:
        fail(f"{what} lines", f"{len(entity.lines)} line primitives, expected 1")
        return None
    line = entity.lines[0]
    pts = line.points
    if line.type != line.LINE_LIST or len(pts) != 24:
        fail(f"{what} lines", f"not a line list of 24 points ({line.type}, {len(pts)})")
        return None
    near = [pts[2 * i] for i in range(4)]
    far = [pts[8 + 2 * i] for i in range(4)]
    # Each face closes: edge i ends where edge i + 1 starts.
    for face, base in (("near", 0), ("far", 8)):
        for i in range(4):
            if not same_point(pts[base + 2 * i + 1], pts[base + 2 * ((i + 1) % 4)]):
                fail(f"{what} {face} face open", f"edge {i} does not meet the next")
    apex = pts[16]
    for i in range(4):
        if not same_point(pts[16 + 2 * i], apex):
            fail(f"{what} rays", f"ray {i} does not start at the apex")
        if not same_point(pts[17 + 2 * i], far[i]):
            fail(f"{what} rays", f"ray {i} does not end at far corner {i}")
        # The near corner lies on the ray, nearer the apex.
        r, n = sub(far[i], apex), sub(near[i], apex)
        t = sum(a * b for a, b in zip(n, r)) / sum(a * a for a in r)
        off = norm(tuple(a - t * b for a, b in zip(n, r)))
        if not (0.0 < t < 1.0 and off <= MM):
            fail(f"{what} near corners", f"corner {i} is not on its ray (t {t:.3f}, off {off:.4f} m)")
    left, right = mid(far[0], far[3]), mid(far[1], far[2])
    bottom, top = mid(far[0], far[1]), mid(far[2], far[3])
    a = (apex.x, apex.y, apex.z)
    ray = lambda m: tuple(x - y for x, y in zip(m, a))
    h = angle_deg(ray(left), ray(right))
    v = angle_deg(ray(bottom), ray(top))
    close(f"{what} hfov (degrees)", h, hfov, DEG)
    close(f"{what} vfov (degrees)", v, vfov, DEG)
    return h, v


def same_fields(embedded, published, what):
    """The schema the channel carries describes the message (and each
    message it uses) with the published fields: names, numbers, types."""
    fds = descriptor_pb2.FileDescriptorSet.FromString(embedded)
    messages = {}
    for f in fds.file:
        for m in f.message_type:
            messages[f"{f.package}.{m.name}" if f.package else m.name] = m
    todo, seen = [published.DESCRIPTOR], set()
    while todo:
        d = todo.pop()
        if d.full_name in seen:
            continue
        seen.add(d.full_name)
        m = messages.get(d.full_name)
        if m is None:
            fail(f"{what} schema", f"the embedded schema lacks {d.full_name}")
            continue
        got = {(f.name, f.number, f.type) for f in m.field}
        want = {(f.name, f.number, f.type) for f in d.fields}
        if got != want:
            fail(f"{what} schema", f"{d.full_name} fields differ: {sorted(got ^ want)}")
        todo.extend(f.message_type for f in d.fields if f.message_type is not None)
    return len(seen)


def meta(entity):
    return {kv.key: kv.value for kv in entity.metadata}


def main():
    mcap_path, expected_path = sys.argv[1], sys.argv[2]
    with open(expected_path) as f:
        want = json.load(f)
    tables = {t["name"]: t for t in want["tables"]}
    hfov, vfov = want["perception"]["hfov_deg"], want["perception"]["vfov_deg"]

    counts = {topic: 0 for topic in CHANNELS}
    schemas = {}
    schema_types = 0
    first_scene = None
    tables_checked = objects_checked = 0
    perceptions, visible, frusta = set(), set(), 0
    openings = []
    with open(mcap_path, "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        for schema, channel, message in reader.iter_messages(topics=list(CHANNELS)):
            topic = channel.topic
            cls = CHANNELS[topic]
            if topic not in schemas:
                where[0] = f"channel {topic}"
                schemas[topic] = {
                    "schema_name": schema.name,
                    "schema_encoding": schema.encoding,
                    "message_encoding": channel.message_encoding,
                }
                want_name = cls.DESCRIPTOR.full_name
                if (schema.name, schema.encoding, channel.message_encoding) != (
                    want_name,
                    "protobuf",
                    "protobuf",
                ):
                    fail(f"{topic} schema name", f"{schema.name}/{schema.encoding}, messages "
                         f"{channel.message_encoding}; expected {want_name}/protobuf")
                schema_types += same_fields(schema.data, cls, topic)
            try:
                msg = cls.FromString(message.data)
            except Exception as e:  # a decode error is a finding, not a crash
                fail(f"{topic} decode", f"log time {message.log_time}: {e}")
                continue
            counts[topic] += 1
            if topic == "/tf" and not msg.transforms:
                fail("/tf empty", f"log time {message.log_time}")
            if topic == "/actor/log" and not msg.message:
                fail("/actor/log empty", f"log time {message.log_time}")
            if topic != "/lab/scene":
                continue

            n = counts[topic]
            where[0] = f"scene {n} (log time {message.log_time})"
            dels = msg.deletions
            if len(dels) != 1 or dels[0].type != SceneEntityDeletion.ALL:
                fail("scene not a snapshot", f"deletions {list(dels)}")
            entities = {}
            for e in msg.entities:
                if e.id in entities:
                    fail(f"{e.id} twice")
                entities[e.id] = e
            for name, t in tables.items():
                e = entities.get(f"table/{name}")
                if e is None or len(e.cubes) != 1:
                    fail(f"table/{name} missing or not one cube")
                    continue
                check_cube(f"table/{name}", e.cubes[0],
                           (t["x"], t["y"], t["height"] / 2.0), t["theta"],
                           (t["depth"], t["width"], t["height"]))
                m = meta(e)
                for key in ("x", "y", "theta", "depth", "width", "height"):
                    close(f"table/{name} metadata {key}", float(m.get(key, "nan")), t[key], MM)
                tables_checked += 1
            if first_scene is None:
                first_scene = sorted(entities)
                for o in want["objects"]:
                    e = entities.get(f"object/{o['name']}/true")
                    if e is None or len(e.cubes) != 1:
                        fail(f"object/{o['name']}/true missing or not one cube")
                        continue
                    t = tables.get(o["table"])
                    if t is None:
                        fail(f"object/{o['name']} table", f"no table {o['table']} expected")
                        continue
                    size = o["size"]
                    check_cube(f"object/{o['name']}/true", e.cubes[0],
                               (o["x"], o["y"], t["height"] + size[2] / 2.0), o["theta"], size)
                    objects_checked += 1
            for id_, e in entities.items():
                if not id_.startswith("perception/"):
                    continue
                m = meta(e)
                perceptions.add(id_)
                if m.get("visible") == "true":
                    visible.add(id_)
                elif m.get("visible") != "false":
                    fail("perception visible", f"{id_}: {m.get('visible')!r}")
                for key, v in (("hfov_deg", hfov), ("vfov_deg", vfov)):
                    close(f"perception metadata {key}", float(m.get(key, "nan")), v, 1e-9)
                where[0] = f"scene {n} (log time {message.log_time}) {id_}"
                hv = check_frustum("perception", e, hfov, vfov)
                if hv is not None:
                    frusta += 1
                    openings.append(hv)

    where[0] = "the file"
    for topic in CHANNELS:
        if counts[topic] == 0:
            fail(f"{topic} no message")
    if first_scene is None:
        fail("no scene message")
    if not perceptions:
        fail("no perception in any scene")
    elif not visible:
        fail("no perception saw what it looked for")
    print(json.dumps({
        "ok": not failures,
        "failures": failures,
        "messages": counts,
        "schemas": schemas,
        "schema_types_compared": schema_types,
        "first_scene_entities": first_scene,
        "tables_checked": tables_checked,
        "objects_checked": objects_checked,
        "perceptions": len(perceptions),
        "perceptions_visible": len(visible),
        "frusta_checked": frusta,
        "hfov_range": [min(h for h, _ in openings), max(h for h, _ in openings)] if openings else None,
        "vfov_range": [min(v for _, v in openings), max(v for _, v in openings)] if openings else None,
    }))


if __name__ == "__main__":
    main()
