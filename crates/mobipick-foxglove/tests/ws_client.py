"""A Foxglove WebSocket client that is not ours, for the live server.

Usage: ws_client.py PORT

Connects to ws://127.0.0.1:PORT with PyPI's `websockets`, offering the
SDK's subprotocol `foxglove.sdk.v1` (channel advertisements with inline
schemas), reads `serverInfo` and `advertise`, subscribes to `/lab/scene`,
and waits for one binary `messageData` frame on that subscription (opcode
1, then the subscription id as u32 and the log time as u64, little-endian,
then the message). It decodes the message with Foxglove's published
`SceneUpdate` class and prints one JSON object. Gives up after 20 s.
"""

import asyncio
import json
import struct
import sys

from websockets.asyncio.client import connect
from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate

SUBPROTOCOL = "foxglove.sdk.v1"
TOPIC = "/lab/scene"
SUBSCRIPTION = 7
GIVE_UP_S = 20.0
MESSAGE_DATA = 1


async def session(port):
    out = {"server_name": None, "topics": []}
    async with connect(
        f"ws://127.0.0.1:{port}",
        subprotocols=[SUBPROTOCOL],
        max_size=None,
        open_timeout=10,
    ) as ws:
        out["subprotocol"] = ws.subprotocol
        channel = None
        async for frame in ws:
            if isinstance(frame, bytes):
                if channel is None:
                    continue  # nothing subscribed yet: not ours
                op = frame[0]
                if op != MESSAGE_DATA or len(frame) < 13:
                    continue
                sub, log_time = struct.unpack_from("<IQ", frame, 1)
                if sub != SUBSCRIPTION:
                    continue
                payload = frame[13:]
                scene = SceneUpdate.FromString(payload)
                out.update({
                    "subscription_id": sub,
                    "log_time": log_time,
                    "payload_len": len(payload),
                    "payload_hex": payload.hex(),
                    "deletions": [d.type for d in scene.deletions],
                    "entities": len(scene.entities),
                    "ids": [e.id for e in scene.entities],
                })
                return out
            msg = json.loads(frame)
            op = msg.get("op")
            if op == "serverInfo":
                out["server_name"] = msg.get("name")
            elif op == "advertise":
                for ch in msg.get("channels", []):
                    out["topics"].append(ch["topic"])
                    if ch["topic"] == TOPIC and channel is None:
                        channel = ch
                        out["channel"] = {
                            k: ch.get(k) for k in ("id", "encoding", "schemaName", "schemaEncoding")
                        }
                        out["schema_bytes"] = len(ch.get("schema", ""))
                        await ws.send(json.dumps({
                            "op": "subscribe",
                            "subscriptions": [{"id": SUBSCRIPTION, "channelId": ch["id"]}],
                        }))
    raise RuntimeError(f"the server closed the connection first: {out}")


def main():
    port = int(sys.argv[1])
    out = asyncio.run(asyncio.wait_for(session(port), GIVE_UP_S))
    print(json.dumps(out))


if __name__ == "__main__":
    main()
