"""List what an MCAP file holds, as JSON on stdout, using the reference
`mcap` package from PyPI (independent of the Rust writer).

Two passes: a linear scan of every record (CRCs validated, no use of the
summary section or indexes), and the indexed reader in log-time order.

    python mcap_inventory.py FILE.mcap
"""

import json
import sys

from mcap.reader import make_reader
from mcap.records import Channel, Header, Message, Metadata, Schema, Statistics
from mcap.stream_reader import StreamReader


def main(path):
    schemas, channels, metadata = {}, {}, {}
    header, statistics = None, None
    file_order_ok = True
    last_time = None
    with open(path, "rb") as f:
        for rec in StreamReader(f, validate_crcs=True).records:
            if isinstance(rec, Header):
                header = {"profile": rec.profile, "library": rec.library}
            elif isinstance(rec, Schema):
                schemas[rec.id] = {
                    "name": rec.name,
                    "encoding": rec.encoding,
                    "json": json.loads(rec.data) if rec.encoding == "jsonschema" else None,
                }
            elif isinstance(rec, Channel):
                if rec.id in channels:
                    continue  # repeated in the summary section
                channels[rec.id] = {
                    "topic": rec.topic,
                    "message_encoding": rec.message_encoding,
                    "schema_id": rec.schema_id,
                    "count": 0,
                    "types": {},
                    "first_log_time": None,
                    "last_log_time": None,
                    "sequences_ok": True,
                    "last_sequence": 0,
                }
            elif isinstance(rec, Message):
                ch = channels[rec.channel_id]
                ch["count"] += 1
                doc = json.loads(rec.data)
                if isinstance(doc, dict) and isinstance(doc.get("type"), str):
                    ch["types"][doc["type"]] = ch["types"].get(doc["type"], 0) + 1
                if ch["first_log_time"] is None:
                    ch["first_log_time"] = rec.log_time
                ch["last_log_time"] = rec.log_time
                if rec.sequence != ch["last_sequence"] + 1:
                    ch["sequences_ok"] = False
                ch["last_sequence"] = rec.sequence
                if last_time is not None and rec.log_time < last_time:
                    file_order_ok = False
                last_time = rec.log_time
            elif isinstance(rec, Metadata):
                metadata[rec.name] = dict(rec.metadata)
            elif isinstance(rec, Statistics):
                statistics = {
                    "message_count": rec.message_count,
                    "channel_count": rec.channel_count,
                    "channel_message_counts": {
                        channels[k]["topic"]: v for k, v in rec.channel_message_counts.items()
                    },
                }

    indexed = {}
    with open(path, "rb") as f:
        for _schema, channel, _message in make_reader(f).iter_messages(log_time_order=True):
            indexed[channel.topic] = indexed.get(channel.topic, 0) + 1

    out = {
        "header": header,
        "channels": {},
        "metadata": metadata,
        "statistics": statistics,
        "indexed_counts": indexed,
        "file_in_log_time_order": file_order_ok,
    }
    for ch in channels.values():
        schema = schemas.get(ch["schema_id"], {})
        out["channels"][ch["topic"]] = {
            "message_encoding": ch["message_encoding"],
            "schema_name": schema.get("name"),
            "schema_encoding": schema.get("encoding"),
            "schema_is_object": isinstance(schema.get("json"), dict),
            "count": ch["count"],
            "types": ch["types"],
            "first_log_time": ch["first_log_time"],
            "last_log_time": ch["last_log_time"],
            "sequences_ok": ch["sequences_ok"],
        }
    json.dump(out, sys.stdout, indent=1, sort_keys=True)


if __name__ == "__main__":
    main(sys.argv[1])
