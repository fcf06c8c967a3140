"""The components the recorder logs at every snapshot, and rows sent as columns.

Every component is converted by rerun's own public batches (rr.components),
so a rerun release that changes their Arrow layout changes them too; a
flush's rows of each entity are then sent in one call (a log call costs
about 70 us, a column of many rows little more). rerun 0.41 converts one
tensor a call (a list of histograms becomes one 2-D tensor, which a BarChart
refuses): a histogram's counts cost about 0.3 ms, most of a snapshot's
histogram cost; the column of a flush's histograms is their rows put end to end.
"""

import numpy as np
import pyarrow as pa
import rerun as rr

from .picture import BINS

# rerun keeps a duration timeline in int64 nanoseconds: simulated times from
# 2^63 ns = 9.2e9 units on cannot be put on `sim_time`. Rows from there on (a
# cooling gas's clock runs away as it cools) are logged on `frame` alone.
LATEST_TIME = 9.2e9


def time_columns(frames, times):
    """The timelines of rows at `frames` and simulated `times` (in order), as
    (rows, index columns) for each run of rows: `frame` and `sim_time` up to
    LATEST_TIME, `frame` alone beyond it."""
    frames, times = np.asarray(frames), np.asarray(times, float)
    timed = int(np.searchsorted(times, LATEST_TIME, side="left"))
    runs = []
    if timed:
        runs.append(
            (
                slice(0, timed),
                [rr.TimeColumn("frame", sequence=frames[:timed]), rr.TimeColumn("sim_time", duration=times[:timed])],
            )
        )
    if timed < len(frames):
        runs.append((slice(timed, len(frames)), [rr.TimeColumn("frame", sequence=frames[timed:])]))
    return runs


# Instances per column sent: rerun's cost per instance grows with a chunk's
# size (16 rows of 50 000 points in one send cost 5x sending them one by one).
SEND_INSTANCES = 1 << 16


class _Arrow:
    """A column's Arrow array, as an rr.ComponentBatchLike for rr.ComponentColumn."""

    def __init__(self, array):
        self.array = array

    def as_arrow_array(self):
        return self.array


class _Described:
    """A component's Arrow array and its descriptor, as Rows.add takes a batch."""

    def __init__(self, descriptor, array):
        self.descriptor, self.array = descriptor, array

    def component_descriptor(self):
        return self.descriptor

    def as_arrow_array(self):
        return self.array


class Tensors:
    """1-D tensors of one dtype as the TensorData component of `descriptor`.
    rerun converts one in about 0.12 ms of Python (a cooling gas's histograms
    and laws: most of a snapshot); this builds the same Arrow array with
    pyarrow in 0.02 ms, to the layout rerun itself gives one tensor of the
    dtype, so that a release that changes the layout changes this too
    (tests/test_recording.py checks the two agree)."""

    def __init__(self, dtype, descriptor):
        self.dtype = dtype
        template = rr.components.TensorDataBatch(np.zeros(1, dtype)).described(descriptor)
        self.descriptor = template.component_descriptor()
        array = template.as_arrow_array()
        self.struct = array.type
        self.union = self.struct.field("buffer").type
        code = array.field("buffer").type_codes[0].as_py()
        self.child = list(self.union.type_codes).index(code)
        self.empty = [pa.array([], type=self.union.field(k).type) for k in range(self.union.num_fields)]
        self.type_ids = pa.py_buffer(np.array([code], np.int8))
        self.offsets = pa.py_buffer(np.array([0], np.int32))
        self.names = pa.nulls(1, type=self.struct.field("names").type)

    def __call__(self, values):
        values = np.ascontiguousarray(values, self.dtype)
        n = len(values)
        children = list(self.empty)
        children[self.child] = pa.ListArray.from_arrays(
            pa.array([0, n], pa.int32()), pa.array(values), type=self.union.field(self.child).type
        )
        buffer = pa.Array.from_buffers(self.union, 1, [None, self.type_ids, self.offsets], children=children)
        shape = pa.array([[n]], type=self.struct.field("shape").type)
        return _Described(
            self.descriptor, pa.StructArray.from_arrays([shape, self.names, buffer], fields=list(self.struct))
        )


class Bars:
    """The components of a speed histogram and of its law, for BINS bins. Bars
    are drawn from their abscissa to abscissa + width."""

    def __init__(self, bins=BINS):
        self.bins = bins
        self.counts = Tensors(np.int64, rr.BarChart.descriptor_values())  # a histogram's counts (int64, as ever)
        self.expected = Tensors(np.float64, rr.BarChart.descriptor_values())  # a law's expected counts
        self.abscissa = Tensors(np.float64, rr.BarChart.descriptor_abscissa())

    @staticmethod
    def color(rgb):
        """A static colour for a bar chart (BarChart.from_fields fails to convert one in rerun 0.41)."""
        return [rr.components.ColorBatch(rgb).described(rr.BarChart.descriptor_color())]

    def placement(self, top, fraction=1.0):
        """Abscissa and widths of bars `fraction` of a bin wide, centred in the bins of [0, top]."""
        width = top / self.bins
        return self.bars_at((np.arange(self.bins) + 0.5 * (1.0 - fraction)) * width, fraction * width)

    def bars_at(self, left, width):
        """Abscissa and widths of bars `width` wide from each of `left`."""
        return [
            self.abscissa(np.asarray(left, float)),
            rr.components.LengthBatch(np.full(len(left), width, np.float32)).described(rr.BarChart.descriptor_widths()),
        ]


class Images:
    """RGBA images of one shape; their format, which never changes, is logged
    once, statically, and each image's buffer alone (rr.Image costs 0.17 ms, a
    buffer 0.015 ms)."""

    def __init__(self, shape):
        self.format = [
            b
            for b in rr.Image(np.zeros((*shape, 4), np.uint8)).as_component_batches()
            if b.component_descriptor() == rr.Image.descriptor_format()
        ]

    def __call__(self, image):
        return [
            rr.components.ImageBufferBatch(np.ascontiguousarray(image, np.uint8).ravel()).described(
                rr.Image.descriptor_buffer()
            )
        ]


class Rows:
    """Rows of components logged at frames, sent to rerun as columns: one call
    per entity and flush instead of one per row, in sends of at most
    SEND_INSTANCES instances."""

    def __init__(self):
        self.pending = {}  # (entity, component names) -> (descriptors, frames, times, one list of arrays per component)

    def add(self, entity, frame, batches):
        batches = list(batches)
        key = (entity, tuple(str(b.component_descriptor()) for b in batches))
        if key not in self.pending:
            self.pending[key] = ([b.component_descriptor() for b in batches], [], [], [[] for _ in batches])
        _, frames, times, columns = self.pending[key]
        frames.append(frame.index)
        times.append(frame.time)
        for column, b in zip(columns, batches):
            column.append(b.as_arrow_array())

    def send(self, rec):
        for (entity, _), (descriptors, frames, times, columns) in self.pending.items():
            sizes = np.cumsum([max(len(a) for a in row) for row in zip(*columns)])
            start = 0
            while start < len(frames):
                base = sizes[start - 1] if start else 0
                stop = max(start + 1, int(np.searchsorted(sizes, base + SEND_INSTANCES, side="right")))
                for rows, indexes in time_columns(frames[start:stop], times[start:stop]):
                    chunk = [c[start:stop][rows] for c in columns]
                    rec.send_columns(
                        entity,
                        indexes=indexes,
                        columns=[
                            rr.ComponentColumn(d, _Arrow(pa.concat_arrays(c)), lengths=[len(a) for a in c])
                            for d, c in zip(descriptors, chunk)
                        ],
                    )
                start = stop
        self.pending = {}
