"""Watch a whole live run as a Foxglove WebSocket client that is not ours.

Usage: ws_watch.py PORT [GIVE_UP_S]

Connects to ws://127.0.0.1:PORT with PyPI's `websockets` (subprotocol
`foxglove.sdk.v1`), subscribes to `/lab/scene`, `/actor/utility` and
`/actor/log` as they are advertised, and collects every message until the
server closes the connection or GIVE_UP_S (default 60) seconds pass. Scenes
are decoded with Foxglove's published `SceneUpdate` class, logs with `Log`,
the utility as JSON. Prints one JSON object: what came, and the wall time
(monotonic, s) from the connection's opening to its close.
"""

import asyncio
import json
import struct
import sys
import time

from websockets.asyncio.client import connect
from websockets.exceptions import ConnectionClosed
from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate
from foxglove_schemas_protobuf.Log_pb2 import Log

SUBPROTOCOL = "foxglove.sdk.v1"
TOPICS = {"/lab/scene": 1, "/actor/utility": 2, "/actor/log": 3}
MESSAGE_DATA = 1


def stamp(ts):
    return ts.seconds + ts.nanos * 1e-9


async def session(port, out):
    async with connect(
        f"ws://127.0.0.1:{port}",
        subprotocols=[SUBPROTOCOL],
        max_size=None,
        open_timeout=10,
    ) as ws:
        opened = time.monotonic()
        out["connected"] = True
        out["subprotocol"] = ws.subprotocol
        by_sub = {}
        try:
            async for frame in ws:
                if isinstance(frame, bytes):
                    if len(frame) < 13 or frame[0] != MESSAGE_DATA:
                        continue
                    sub, log_time = struct.unpack_from("<IQ", frame, 1)
                    topic = by_sub.get(sub)
                    payload = frame[13:]
                    if topic == "/lab/scene":
                        scene = SceneUpdate.FromString(payload)
                        stamps = [stamp(e.timestamp) for e in scene.entities]
                        out["scenes"].append({
                            "log_time": log_time,
                            "deletions": [d.type for d in scene.deletions],
                            "ids": [e.id for e in scene.entities],
                            "t_min": min(stamps) if stamps else None,
                            "t_max": max(stamps) if stamps else None,
                        })
                    elif topic == "/actor/utility":
                        u = json.loads(payload)
                        u["log_time"] = log_time
                        out["utility"].append(u)
                    elif topic == "/actor/log":
                        m = Log.FromString(payload)
                        out["log"].append({
                            "t": stamp(m.timestamp), "level": m.level, "message": m.message,
                        })
                    else:
                        out["unknown"] += 1
                    continue
                msg = json.loads(frame)
                op = msg.get("op")
                if op == "serverInfo":
                    out["server_name"] = msg.get("name")
                elif op == "advertise":
                    subs = []
                    for ch in msg.get("channels", []):
                        out["topics"].append(ch["topic"])
                        sid = TOPICS.get(ch["topic"])
                        if sid is not None and sid not in by_sub:
                            by_sub[sid] = ch["topic"]
                            subs.append({"id": sid, "channelId": ch["id"]})
                    if subs:
                        await ws.send(json.dumps({"op": "subscribe", "subscriptions": subs}))
        except ConnectionClosed:
            pass
        out["wall_s"] = time.monotonic() - opened
        out["closed_by_server"] = True
        out["close_code"] = ws.close_code


async def watch(port, give_up, out):
    try:
        await asyncio.wait_for(session(port, out), give_up)
    except asyncio.TimeoutError:
        out["timed_out"] = True


def main():
    port = int(sys.argv[1])
    give_up = float(sys.argv[2]) if len(sys.argv) > 2 else 60.0
    out = {
        "connected": False, "server_name": None, "topics": [], "scenes": [],
        "utility": [], "log": [], "unknown": 0, "closed_by_server": False,
        "timed_out": False,
    }
    try:
        asyncio.run(watch(port, give_up, out))
    except Exception as e:  # reported, not hidden: the test reads `error`
        out["error"] = f"{type(e).__name__}: {e}"
    print(json.dumps(out))


if __name__ == "__main__":
    main()
