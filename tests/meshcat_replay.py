"""Reading a Meshcat static HTML replay back: the messages it replays, decoded (for tests)."""

from __future__ import annotations

import base64
import re

_BLOB = re.compile(r"data:application/octet-binary;base64,([A-Za-z0-9+/=]+)")


def replay_messages(html: str) -> list[dict]:
    """The Meshcat commands (set_object, set_transform, set_property, set_animation …) that `html` replays."""
    import msgpack

    return [msgpack.unpackb(base64.b64decode(blob), raw=False, strict_map_key=False) for blob in _BLOB.findall(html)]


def animated_property(html: str, prefix: str, name: str = "visible") -> dict[str, list[tuple[float, object]]]:
    """Per path under `prefix`: the recorded keys (time in s, value) of the property `name`."""
    tracks = {}
    for msg in replay_messages(html):
        if msg.get("type") != "set_animation":
            continue
        for animation in msg["animations"]:
            if not animation["path"].startswith(prefix):
                continue
            fps = animation["clip"]["fps"]
            for track in animation["clip"]["tracks"]:
                if track["name"] == f".{name}":
                    tracks[animation["path"]] = [(key["time"] / fps, key["value"]) for key in track["keys"]]
    return tracks


def shown_at(tracks: dict[str, list[tuple[float, object]]], t: float) -> int:
    """How many of the paths in `tracks` are visible at time `t` (the latest key at or before it)."""
    count = 0
    for keys in tracks.values():
        before = [value for time, value in keys if time <= t + 1e-9]
        count += bool(before and before[-1])
    return count
