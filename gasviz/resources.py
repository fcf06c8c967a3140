"""What a run will need, estimated before it starts: memory and disk space.
Rough (within a factor of 2), so only what clearly will not fit is refused."""

import math
import os

from .recording.picture import FieldGrid

QUEUED_BYTES = 32 << 20  # the frames waiting for the recorder's thread hold at most this, or 8 frames

# Bytes per disc: the engine's state (about 170), the caller's copies made at
# the start and placement's grid; with a recording, the frames waiting for the
# recorder's thread (positions, velocities, speeds and energies: 48 bytes each,
# 8 of them and a few more, or more frames of a small run, within QUEUED_BYTES)
# and the snapshots gathered between two flushes (positions and colours).
ENGINE_BYTES = 350
RECORDING_BYTES = 750


def memory_available():
    """Memory the system can give without swapping (MemAvailable), or None where unknown."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return None


def memory_needed(scene, recording):
    """Bytes a run of `scene` needs: its parts are all built before the first runs."""
    discs = sum(part.n + 1 for _, part in scene.parts())
    return discs * ENGINE_BYTES + (discs * RECORDING_BYTES + QUEUED_BYTES if recording else 0)


def recording_size(scene):
    """Bytes a recording of `scene` will take: its snapshots' positions (8
    bytes a disc), colours (4) and collisions (8 a point, about 0.3 a disc a
    frame in the gases), and its fields; the scalars are small beside them."""
    total = 0.0
    for _, part in scene.parts():
        snapshots = part.fps * part.expected_duration() / scene.box_every + 2
        per_disc = 8 + (4 if scene.color != "species" else 0) + (2.4 if scene.collisions else 0)
        cells = math.prod(FieldGrid((1.0, 1.0), part.n).shape) if scene.fields else 0
        total += snapshots * (part.n * per_disc + len(part.fields_drawn) * cells * 4)
    return total


def kernels_in_words(kernels):
    """The kind of box and physics the engine is compiled for (Scene.kernels()), as a reader says it:
    "a walled box", "a box periodic along x, with gravity and a thermal wall"."""
    periodic = kernels["periodic"]
    periodic = (periodic, periodic) if isinstance(periodic, bool) else tuple(periodic)
    box = {
        (False, False): "a walled box",
        (True, True): "a periodic box",
        (True, False): "a box periodic along x",
        (False, True): "a box periodic along y",
    }[periodic]
    physics = [
        words
        for key, words in (("gravity", "gravity"), ("thermal", "a thermal wall"), ("vibrating", "a vibrating floor"))
        if kernels.get(key)
    ]
    if not physics:
        return box
    return f"{box}, with " + (" and ".join([", ".join(physics[:-1]), physics[-1]]) if len(physics) > 1 else physics[0])
