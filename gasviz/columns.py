"""rerun components built straight as Arrow arrays, and rows sent as columns.

rerun 0.41's Python conversions cost more than the simulation between two
frames of a small scene (a BarChart 0.4-0.5 ms, an Image 0.17 ms, a log call
about 70 us): the recorder builds the few components it logs at every frame
from templates rerun made itself, so that only the numbers change, and sends
a flush's rows of each entity in one call.
"""

import numpy as np
import pyarrow as pa
import rerun as rr
from rerun._baseclasses import DescribedComponentBatch

from .picture import BINS

# Instances per column sent: rerun's cost per instance grows with a chunk's
# size (16 rows of 50 000 points in one send cost 5x sending them one by one).
SEND_INSTANCES = 1 << 16


class _Arrow:
    """A component batch that is already an Arrow array."""

    def __init__(self, array):
        self.array = array

    def as_arrow_array(self):
        return self.array


def batch(descriptor, array):
    return DescribedComponentBatch(_Arrow(array), descriptor)


class TensorBatch:
    """A BarChart component holding one 1-D tensor, built straight as an Arrow
    array: rerun 0.41's conversion of a BarChart costs 0.4-0.5 ms, this 0.1 ms.
    The layout (shape, names, the variant of the buffer union that holds the
    numbers) is taken from a batch rerun itself built, so only the numbers change."""

    def __init__(self, template, variant):
        self.descriptor = template.component_descriptor()
        array = template.as_arrow_array()
        self.fields = list(array.type)
        self.shape, self.names = array.field("shape"), array.field("names")
        self.union = array.type.field("buffer").type
        self.slot = next(k for k in range(self.union.num_fields) if self.union.field(k).name == variant)
        self.dtype = self.union.field(self.slot).type.value_type
        self.children = [pa.array([], type=self.union.field(k).type) for k in range(self.union.num_fields)]
        self.type_ids = pa.array([self.union.type_codes[self.slot]], pa.int8()).buffers()[1]
        self.offsets = pa.array([0], pa.int32()).buffers()[1]
        self.list_offsets = pa.array([0, len(template.as_arrow_array().field("buffer")[0].value)], pa.int32())

    def __call__(self, numbers):
        children = list(self.children)
        children[self.slot] = pa.ListArray.from_arrays(self.list_offsets, pa.array(numbers, self.dtype),
                                                       type=self.union.field(self.slot).type)
        buffer = pa.Array.from_buffers(self.union, 1, [None, self.type_ids, self.offsets], children=children)
        return batch(self.descriptor, pa.StructArray.from_arrays([self.shape, self.names, buffer], fields=self.fields))


class Bars:
    """The components of a speed histogram and of its law, for BINS bins. Bars
    are drawn from their abscissa to abscissa + width."""

    def __init__(self, bins=BINS):
        chart = rr.BarChart(np.zeros(bins, np.int64), abscissa=np.zeros(bins), widths=np.ones(bins, np.float32))
        template = {str(b.component_descriptor()).split(":")[-1]: b for b in chart.as_component_batches()}
        self.counts = TensorBatch(template["values"], "I64")
        self.expected = TensorBatch(template["values"], "F64")
        self.abscissa = TensorBatch(template["abscissa"], "F64")
        self.widths = template["widths"].component_descriptor()
        self.bins = bins

    def color(self, rgb):
        """A static colour for a bar chart (BarChart.from_fields fails to convert one in rerun 0.41)."""
        return [b for b in rr.BarChart(np.zeros(self.bins), color=rgb).as_component_batches()
                if str(b.component_descriptor()).endswith(":color")]

    def placement(self, top, fraction=1.0):
        """Abscissa and widths of bars `fraction` of a bin wide, centred in the bins of [0, top]."""
        width = top / self.bins
        left = (np.arange(self.bins) + 0.5 * (1.0 - fraction)) * width
        return [self.abscissa(left), batch(self.widths, pa.array(np.full(self.bins, fraction * width), pa.float32()))]


class Images:
    """RGBA images of one shape, their buffers built straight as Arrow arrays
    (rr.Image costs 0.17 ms, this 0.02 ms); their format, which never changes,
    is logged once, statically."""

    def __init__(self, shape):
        batches = {str(b.component_descriptor()).split(":")[-1]: b
                   for b in rr.Image(np.zeros((*shape, 4), np.uint8)).as_component_batches()}
        self.format = [batches["format"]]
        self.descriptor = batches["buffer"].component_descriptor()
        self.type = batches["buffer"].as_arrow_array().type
        self.offsets = pa.array([0, shape[0] * shape[1] * 4], pa.int32())

    def __call__(self, image):
        return [batch(self.descriptor, pa.ListArray.from_arrays(self.offsets, pa.array(image.ravel(), pa.uint8()),
                                                                type=self.type))]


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
                rec.send_columns(
                    entity, indexes=[rr.TimeColumn("frame", sequence=frames[start:stop]),
                                     rr.TimeColumn("sim_time", duration=times[start:stop])],
                    columns=[rr.ComponentColumn(d, _Arrow(pa.concat_arrays(c[start:stop])),
                                                lengths=[len(a) for a in c[start:stop]])
                             for d, c in zip(descriptors, columns)])
                start = stop
        self.pending = {}
