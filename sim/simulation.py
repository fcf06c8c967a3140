"""Simulation: the public face of the engine.

It takes a starting configuration (checked by sim.inputs, built into the
engine's arrays by sim.build), owns those arrays, runs the Numba event loop to
a stop condition, changes a run as it goes, and hands back synchronised frames
(sim.frame) in the caller's disc order (inside, discs are kept in cell order).
"""

import math
from enum import Enum

import numpy as np

from . import boundary, build, changes, engine, inputs, physics, saving
from .frame import Events, Frame
from .observables import kinetic_energies, sum_by_species
from .queue import tree_levels
from .rebase import rebase_and_sort
from .state import PARAMS, caller_order, discs_at, empty_log, nbytes

# Events processed per call into Numba: bounds the time between progress
# callbacks. Chunking never changes the trajectory.
CHUNK_EVENTS = 1 << 18

# From how many discs on the engine prefetches the likely next event's records
# (below, the search for it costs more than the misses it hides: -19 % at
# N = 4 096, -6 % at 50 000; +10 % at 262 144, +20-30 % at 10^6).
LOOKAHEAD_FROM = 200_000
# Tree levels searched by default: the next event lies outside them only when it
# is in the root's own subtree below them, a share 8^-3 of the discs.
LOOKAHEAD_LEVELS = 3


class StopReason(str, Enum):
    """Why a run stopped."""

    TIME = "time"
    COLLISIONS = "collisions_per_disc"
    ENERGY = "energy_fraction"
    MAX_EVENTS = "max_events"
    NO_EVENTS = "no_events"  # nothing left to happen: every disc at rest
    STALLED = "stalled"  # 2^20 events without the clock moving: inelastic collapse; use tc > 0


_REASONS = {
    engine.STOP_TIME: StopReason.TIME,
    engine.STOP_COLLISIONS: StopReason.COLLISIONS,
    engine.STOP_ENERGY: StopReason.ENERGY,
    engine.STOP_MAX_EVENTS: StopReason.MAX_EVENTS,
    engine.STOP_NO_EVENTS: StopReason.NO_EVENTS,
    engine.STOP_STALLED: StopReason.STALLED,
}


class Simulation:
    """Hard discs in the box [0, Lx] x [0, Ly], with hard walls or periodic.

    positions, velocities: (N, 2); radii, masses: scalars or (N,); restitution
    applies to pair collisions, wall_restitution (default: the same) to walls;
    tc is the TC-model contact duration (0 switches it off); species an integer
    label per disc. periodic: True for a periodic box, or one flag per axis
    ((True, False): periodic in x, walls at y = 0 and Ly); a periodic axis has
    no walls, discs wrap across it and meet at their nearest image, and
    positions are given in [0, L) (`unwrapped_positions` follow the discs
    across the seams). Engine settings: cell_size (default: the largest contact
    distance or the size that holds about 0.4 discs per cell, whichever is larger; never
    below the contact distance) and sort_interval (events between re-basing the
    clock and renumbering discs in cell order; default 16 N) and lookahead
    (levels of the event tree searched for the likely next event, whose
    records are then prefetched during the current one; default: 3 from
    N = 200 000 on, below which the search costs more than it saves; 0
    switches it off). lookahead changes the speed only; cell_size and
    sort_interval change the trajectory too, by round-off.

    Fields and driven walls (sim.physics), each compiled only for the runs
    that have it: gravity, (gx, gy), bends each flight into a parabola;
    wall_temperature, {wall: kT} ("left", "right", "bottom", "top"), makes
    those walls thermal: a disc leaves one with a velocity drawn from the
    flux-weighted Maxwell law at its kT, the draw keyed on `seed`, the disc
    and its collision count (sim.draws); floor_vibration, (A, w), moves the
    floor as y = A sin(w t) (time from the simulation's start), the discs
    meeting it where it is (sim.driven) under the study's wall law in its frame.
    """

    def __init__(
        self,
        positions,
        velocities,
        radii,
        masses,
        box=(1.0, 1.0),
        restitution=1.0,
        wall_restitution=None,
        tc=0.0,
        species=None,
        cell_size=None,
        sort_interval=None,
        lookahead=None,
        periodic=False,
        gravity=None,
        wall_temperature=None,
        floor_vibration=None,
        seed=0,
    ):
        periodic = inputs.periodic_flags(periodic)
        field = physics.settings(gravity, wall_temperature, floor_vibration, seed, periodic)
        positions, velocities, radii, masses, species, (lx, ly), xi, xi_wall, tc, periods = inputs.validated(
            positions, velocities, radii, masses, box, restitution, wall_restitution, tc, species, periodic
        )
        n = len(positions)
        ncx, ncy = build.grid(radii, (lx, ly), cell_size, periods, field["floor_amplitude"])
        if sort_interval is None:
            sort_interval = 16 * max(n, 1024)
        sort_interval = int(sort_interval)
        if sort_interval < 0:
            raise ValueError(f"sort_interval must be >= 0 (0: never), got {sort_interval}")
        depth = len(tree_levels(n)[0]) - 1
        if lookahead is None:
            lookahead = min(LOOKAHEAD_LEVELS, depth) if n >= LOOKAHEAD_FROM else 0
        if isinstance(lookahead, (bool, np.bool_)) or not (
            isinstance(lookahead, (int, np.integer)) and 0 <= lookahead <= depth
        ):
            raise ValueError(f"lookahead must be a whole number of tree levels from 0 to {depth}, got {lookahead!r}")

        physics.check_rest(positions, velocities, radii, (lx, ly), periodic, xi_wall, field)
        st = build.engine_state(
            positions,
            velocities,
            radii,
            masses,
            (lx, ly),
            xi,
            xi_wall,
            tc,
            (ncx, ncy),
            sort_interval,
            lookahead,
            periods,
            field,
        )
        self._adopt(st, radii, masses, species, float(kinetic_energies(velocities, masses).sum()), periodic=periodic)

    def _adopt(self, st, radii, masses, species, initial_kinetic_energy, stop_reason=None, periodic=(False, False)):
        """Take on the engine's state `st`, with the per-disc constants in the caller's order."""
        params = st.params[0]
        self._st = st
        self._n = len(st.disc)
        self._box = (float(params["lx"]), float(params["ly"]))
        self._periodic = tuple(periodic)
        # What the kernels take for each axis (sim.boundary): its period, or None for walls; and for
        # gravity and driven walls (sim.physics): None where the run has none. Each combination is
        # compiled apart. `_flight` is what predicting a disc's next event depends on; the event loop
        # takes the thermal walls besides.
        self._periods = boundary.periods(self._box, self._periodic)
        self._gravity, vibrating, thermal = physics.kinds(params)
        self._flight = (*self._periods, self._gravity, vibrating)
        self._kinds = (*self._flight, thermal)
        self._restitution = (float(params["xi"]), float(params["xi_wall"]))
        self._tc = float(params["tc"])
        # Per-disc constants in the caller's order, read-only: the engine never
        # changes them, so they are kept rather than gathered back at every read.
        self._constants = {}
        for name, values in (("radii", radii), ("masses", masses), ("species", species)):
            values = np.array(values)
            values.flags.writeable = False
            self._constants[name] = values
        self.initial_kinetic_energy = initial_kinetic_energy
        self.stop_reason = stop_reason

    # ---- saving and loading ----
    def save(self, path, species_names=None):
        """Write the whole state to one .npz file (whole or not at all): the
        engine's records, from which `load` continues bit for bit, and in the
        caller's order positions and velocities now, radii, masses, species,
        box, restitutions, tc, time, counters and engine settings (see
        sim.saving); `species_names` ({label: name}) names the species for
        whoever reads the file (sim.saving.species_names)."""
        saving.save(self, path, species_names)

    @classmethod
    def load(cls, path):
        """The simulation saved in `path`, continuing exactly as the saved one
        would have. A file of another format version, truncated, or whose
        arrays disagree is refused with a ValueError saying why."""
        arrays = saving.read(path)
        simulation = cls.__new__(cls)
        reason = str(arrays["stop_reason"])
        simulation._adopt(
            saving.restore(arrays),
            arrays["radii"],
            arrays["masses"],
            arrays["species"],
            float(arrays["initial_kinetic_energy"]),
            StopReason(reason) if reason else None,
            tuple(bool(f) for f in arrays["periodic"]),
        )
        return simulation

    # ---- changing it as it runs ----
    def set_velocities(self, velocities, discs=None):
        """New velocities at `time`: one row for every disc, or for each disc of
        `discs` (the caller's indices, each once). Only those discs' events are
        predicted again; the run then goes on as one started from this state.
        The kinetic energy becomes that of the new velocities. A disc's
        collision count (collision_counts) counts this change too: it counts the
        changes of its velocity."""
        chosen = np.arange(self._n) if discs is None else self._disc_list(discs)
        velocities = inputs.vectors(velocities, "velocities")
        if len(velocities) != len(chosen):
            raise ValueError(f"velocities has {len(velocities)} rows for {len(chosen)} disc(s)")
        inputs.check_finite(velocities, "velocities")
        if self._gravity is not None:
            after = self.velocities
            after[chosen] = velocities
            physics.check_rest(
                self.positions, after, self.radii, self._box, self._periodic, self._restitution[1], self._st.params[0]
            )
        engine_index = np.empty(self._n, np.int64)
        engine_index[self._st.ident] = np.arange(self._n)
        changes.change_velocities(
            self._st, engine_index[chosen], np.ascontiguousarray(velocities, float), *self._flight
        )
        self._st.clock[0]["kinetic_energy"] = self.kinetic_energy() + self.potential_energy()

    def add_discs(self, positions, velocities, radii, masses, species=0):
        """New discs at `time`, numbered after the others (n, n + 1, ...); one
        that would overlap another disc or reach through a wall is refused
        with a ValueError naming it, and the run is left as it was. The state
        is rebuilt (see _rebuild): every disc's event is predicted again."""
        positions, velocities = inputs.vectors(positions, "positions"), inputs.vectors(velocities, "velocities")
        k = len(positions)
        if len(velocities) != k:  # checked here, not with the discs there: those would be counted in
            raise ValueError(f"the new discs: velocities has {len(velocities)} rows but positions has {k}")
        added = (
            positions,
            velocities,
            inputs.per_disc(radii, k, "radii"),
            inputs.per_disc(masses, k, "masses"),
            inputs.per_disc(species, k, "species", dtype=np.int64),
        )
        together = [
            np.concatenate([old, new])
            for old, new in zip((self.positions, self.velocities, self.radii, self.masses, self.species), added)
        ]
        try:
            checked = inputs.validated(
                *together[:4],
                self._box,
                *self._restitution,
                self._tc,
                together[4],
                self._periodic,
                physics.floor_height(self._st.params[0], self._st.clock[0]["now"]),
            )
            physics.check_rest(
                *checked[:2], checked[2], self._box, self._periodic, self._restitution[1], self._st.params[0]
            )
        except ValueError as error:
            raise ValueError(f"the new discs (numbered from {self._n}): {error}") from None
        self._rebuild(*checked[:5])

    def remove_discs(self, discs):
        """Take the discs listed (the caller's indices) out at `time`; the others
        keep their order and are numbered again from 0. The state is rebuilt
        (see _rebuild)."""
        gone = self._disc_list(discs)
        keep = np.ones(self._n, bool)
        keep[gone] = False
        if not keep.any():
            raise ValueError("remove_discs would leave no disc")
        self._rebuild(
            self.positions[keep],
            self.velocities[keep],
            self.radii[keep],
            self.masses[keep],
            self.species[keep],
            {name: values[keep] for name, values in self._carried().items()},
        )

    def _carried(self):
        """What each disc carries into a rebuilt state (see _rebuild), in the caller's order."""
        return {
            "counter": self.collision_counts,
            "last_collision": self._external(self._st.last_collision),
            "image": self.image_counts,
        }

    def _rebuild(self, positions, velocities, radii, masses, species, carried=None):
        """A new engine state for these discs (the caller's order) at `time`, predicted afresh as a new
        Simulation's would be, the clock's origin moved to now: the run then goes on as one started
        from this state. The first discs keep their counters, last collisions and image counts
        (`carried`, by default those of discs 0, 1, ... now); the run's counters, clock and settings
        are kept, and so are the cells unless a larger disc needs larger ones."""
        if carried is None:
            carried = self._carried()
        added = len(positions) - len(carried["counter"])
        carried = {
            "counter": np.concatenate([carried["counter"], np.zeros(added, np.int64)]),
            "last_collision": np.concatenate([carried["last_collision"], np.full(added, -np.inf)]),
            "image": np.concatenate([carried["image"], np.zeros((added, 2), np.int64)]),
        }
        params = self._st.params[0]
        cells = (int(params["ncx"]), int(params["ncy"]))
        floor_amplitude = float(params["floor_amplitude"])
        if min(params["cell_width"], params["cell_height"]) < max(
            build.largest_contact(radii), floor_amplitude + np.max(radii)
        ):
            cells = build.grid(radii, self._box, None, self._periods, floor_amplitude)
        lookahead = min(int(params["lookahead"]), len(tree_levels(len(positions))[0]) - 1)
        time = self.time
        counts, clock = self._st.counts[0].copy(), self._st.clock[0].copy()
        clock["base"], clock["now"] = time, 0.0
        carried.update(counts=counts, clock=clock)
        field = {name: params[name] for name in PARAMS.names[PARAMS.names.index("gx") :]}
        field["floor_phase"] = physics.floor_phase(params, self._st.clock[0]["now"])  # at the new clock's 0
        st = build.engine_state(
            positions,
            velocities,
            radii,
            masses,
            self._box,
            *self._restitution,
            self._tc,
            cells,
            int(params["sort_interval"]),
            lookahead,
            self._periods,
            field,
            carried,
        )
        self._adopt(st, radii, masses, species, self.initial_kinetic_energy, self.stop_reason, self._periodic)

    def _disc_list(self, discs):
        """`discs` as an array of the caller's indices, each a disc of this simulation and listed once."""
        chosen = np.asarray(discs)
        if chosen.ndim != 1 or not (np.issubdtype(chosen.dtype, np.integer) or len(chosen) == 0):
            raise ValueError(f"discs must be a list of disc indices, got {discs!r}")
        chosen = chosen.astype(np.int64)
        outside = (chosen < 0) | (chosen >= self._n)
        if outside.any():
            shown = ", ".join(str(i) for i in chosen[outside][:10])
            raise ValueError(f"disc(s) {shown} are not discs of this simulation (0 to {self._n - 1})")
        if len(np.unique(chosen)) != len(chosen):
            raise ValueError("discs lists a disc more than once")
        return chosen

    def set_restitution(self, xi, wall=None):
        """Restitution from now on: `xi` for pair collisions and `wall` for the
        walls' (None: the walls keep theirs)."""
        xi = inputs.check_fraction(xi, "restitution")
        xi_wall = self._restitution[1] if wall is None else inputs.check_fraction(wall, "wall restitution")
        if self._gravity is not None:
            physics.check_rest(
                self.positions, self.velocities, self.radii, self._box, self._periodic, xi_wall, self._st.params[0]
            )
        self._st.params[0]["xi"], self._st.params[0]["xi_wall"] = xi, xi_wall
        self._restitution = (xi, xi_wall)

    def set_tc(self, tc):
        """The TC model's contact duration from now on (0: off)."""
        tc = inputs.check_tc(tc)
        self._st.params[0]["tc"] = tc
        self._tc = tc

    # ---- reading the state, in the caller's disc order ----
    def _external(self, values):
        return caller_order(values, self._st.ident)

    @property
    def n(self):
        return self._n

    @property
    def box(self):
        return self._box

    @property
    def periodic(self):
        """(x, y): whether each axis is periodic."""
        return self._periodic

    @property
    def gravity(self):
        """(gx, gy), or None for a run without gravity."""
        return self._gravity

    @property
    def wall_temperature(self):
        """{wall: kT} of the thermal walls ("left", "right", "bottom", "top"), {} for none."""
        kT = self._st.params[0]["wall_kT"]
        return {name: float(kT[k]) for name, k in physics.WALLS.items() if kT[k] > 0}

    @property
    def floor_vibration(self):
        """(amplitude, angular frequency) of a floor at y = A sin(w t), or None for one at rest."""
        params = self._st.params[0]
        return (float(params["floor_amplitude"]), float(params["floor_omega"])) if params["floor_amplitude"] else None

    @property
    def floor(self):
        """Where the floor is now: y = A sin(w t) for a vibrating floor, else 0."""
        return physics.floor_height(self._st.params[0], self._st.clock[0]["now"])

    @property
    def seed(self):
        """The key of the thermal walls' draws."""
        return int(self._st.params[0]["seed"])

    @property
    def restitution(self):
        """(pair, wall) restitution coefficients."""
        return self._restitution

    @property
    def tc(self):
        return self._tc

    @property
    def time(self):
        return float(self._st.clock[0]["base"] + self._st.clock[0]["now"])

    def _discs(self, periods=None):
        """(positions, velocities) at `time`, new arrays, in the caller's order (see state.discs_at)."""
        st = self._st
        return discs_at(st.disc, st.params, st.ident, st.clock[0]["now"], periods or self._periods, self._gravity)

    @property
    def positions(self):
        """Positions at `time` (a copy), in [0, L) on a periodic axis."""
        return self._discs()[0]

    @property
    def unwrapped_positions(self):
        """Positions at `time` as if the box went on across its periodic seams:
        each disc's position plus the periods it has crossed (`image_counts`
        times L), so that displacements and diffusion read across the seams.
        On a walled axis, the positions."""
        return self._discs((None, None))[0] + self.image_counts * np.array(self._box)

    @property
    def image_counts(self):
        """(N, 2) integers: how often each disc has crossed each periodic seam, +1 towards +x (+y)."""
        return self._external(self._st.image.copy())

    @property
    def momentum(self):
        """The total momentum, (sum m vx, sum m vy)."""
        return tuple(float(p) for p in (self.masses[:, None] * self.velocities).sum(axis=0))

    @property
    def velocities(self):
        return self._discs()[1]

    @property
    def radii(self):
        """Radius of each disc (read-only, like masses and species)."""
        return self._constants["radii"]

    @property
    def masses(self):
        return self._constants["masses"]

    @property
    def species(self):
        return self._constants["species"]

    @property
    def collision_counts(self):
        """Number of collisions (pair and wall) of each disc, and of the changes
        set_velocities made to its velocity."""
        return self._external(self._st.disc["counter"].copy())

    @property
    def events(self):
        """All events processed: collisions, cell crossings and stale predictions."""
        return int(self._st.counts[0]["events"])

    @property
    def pair_collisions(self):
        return int(self._st.counts[0]["pair"])

    @property
    def wall_collisions(self):
        return int(self._st.counts[0]["wall"])

    @property
    def cell_crossings(self):
        return int(self._st.counts[0]["cross"])

    @property
    def stale_events(self):
        return int(self._st.counts[0]["stale"])

    @property
    def tc_elastic(self):
        """Collisions made elastic by the TC model."""
        return int(self._st.counts[0]["tc_elastic"])

    @property
    def sorts(self):
        """Times the clock was re-based and discs renumbered in cell order."""
        return int(self._st.counts[0]["sorts"])

    @property
    def collisions_per_disc(self):
        return 2.0 * self.pair_collisions / self._n if self._n else 0.0

    @property
    def wall_impulse(self):
        """Total normal momentum given to the walls."""
        return float(self._st.clock[0]["wall_impulse"])

    @property
    def virial(self):
        """Sum over pair collisions of r_ij . dp_i (r_ij = x_i - x_j, dp_i the
        momentum change of i): the collisional part of the pressure."""
        return float(self._st.clock[0]["virial"])

    @property
    def max_overlap(self):
        """Largest overlap of a colliding pair at its collision, as a fraction of
        its contact distance (0 if no pair ever came closer than contact)."""
        return float(self._st.clock[0]["overlap"])

    @property
    def memory_bytes(self):
        return nbytes(self._st)

    def kinetic_energy(self, by_species=False):
        """Total kinetic energy, or {species: kinetic energy}."""
        ke = kinetic_energies(self.velocities, self.masses)
        if by_species:
            return sum_by_species(ke, self.species)
        return float(ke.sum())

    def potential_energy(self):
        """The potential energy in the gravity, -sum m g.x (0 at y = 0 for gravity along -y); 0 without."""
        return physics.potential_energy(self.positions, self.masses, self._gravity)

    # ---- running ----
    def _targets(self, until_time, collisions_per_disc, energy_fraction, max_events):
        if until_time is not None:
            until_time = float(until_time)
            if not until_time >= self.time:
                raise ValueError(f"until_time must not be before the current time {self.time}, got {until_time!r}")
        if collisions_per_disc is not None:
            collisions_per_disc = float(collisions_per_disc)
            if not (collisions_per_disc > 0 and math.isfinite(collisions_per_disc)):
                raise ValueError(f"collisions_per_disc must be positive, got {collisions_per_disc!r}")
        if energy_fraction is not None and self._gravity is not None:
            raise ValueError(
                "energy_fraction stops at a fraction of the kinetic energy, which gravity trades with "
                "height as the discs fly: give until_time, collisions_per_disc or max_events"
            )
        if energy_fraction is not None:
            energy_fraction = float(energy_fraction)
            if not 0.0 <= energy_fraction < 1.0:
                raise ValueError(f"energy_fraction must be in [0, 1), got {energy_fraction!r}")
        if max_events is not None:
            if isinstance(max_events, bool) or int(max_events) != max_events or max_events < 1:
                raise ValueError(f"max_events must be a positive integer, got {max_events!r}")
            max_events = int(max_events)
        if until_time is collisions_per_disc is energy_fraction is max_events is None:
            raise ValueError("give a stop condition: until_time, collisions_per_disc, energy_fraction or max_events")
        if self._n < 2 and collisions_per_disc is not None and until_time is energy_fraction is max_events is None:
            # A lone moving disc would bounce off the walls for ever.
            raise ValueError(
                f"collisions_per_disc can never be reached with {self._n} disc(s): "
                f"add until_time, energy_fraction or max_events"
            )
        pair_target = (
            math.ceil(collisions_per_disc * self._n / 2) if collisions_per_disc is not None else np.iinfo(np.int64).max
        )
        ke_target = energy_fraction * self.initial_kinetic_energy if energy_fraction is not None else -np.inf
        return until_time, pair_target, ke_target, max_events

    def _advance(self, until_time, pair_target, ke_target, max_events, log, logged, progress, keep=None):
        """Call the engine until a stop condition other than a full log or a chunk's end,
        logging events into `logged` (at most `keep` rows, if given; then no more).
        Returns the engine's stop code and the number of events processed."""
        st = self._st
        done = 0
        while True:
            t_stop = np.inf if until_time is None else until_time - st.clock[0]["base"]
            chunk = CHUNK_EVENTS if max_events is None else min(CHUNK_EVENTS, max_events - done)
            before = st.counts[0]["events"]
            code = engine.advance(st, *log, t_stop, pair_target, ke_target, chunk, *self._kinds)
            done += int(st.counts[0]["events"] - before)
            if st.counts[0]["logged"]:
                k = int(st.counts[0]["logged"])
                logged.append(Events.from_log(log[0][:k], log[1][:k]))
                st.counts[0]["logged"] = 0
                if keep is not None and sum(len(e.t) for e in logged) >= keep:
                    log = empty_log(0)
            if progress is not None:
                progress(self)
            if code == engine.STOP_SORT:
                rebase_and_sort(st, self._gravity)
                continue
            if code == engine.STOP_LOG_FULL:
                continue
            if code == engine.STOP_MAX_EVENTS and (max_events is None or done < max_events):
                continue
            return code, done

    def run(self, until_time=None, collisions_per_disc=None, energy_fraction=None, max_events=None, progress=None):
        """Advance to the first stop condition met and return why (a StopReason).

        until_time: absolute simulated time; collisions_per_disc: average pair
        collisions per disc counted from the start (2 x pairs / N);
        energy_fraction: remaining fraction of the initial kinetic energy;
        max_events: events of any kind in this call. progress, if given, is
        called with the simulation every so often.
        """
        until_time, pair_target, ke_target, max_events = self._targets(
            until_time, collisions_per_disc, energy_fraction, max_events
        )
        code, _ = self._advance(until_time, pair_target, ke_target, max_events, empty_log(0), [], progress)
        self.stop_reason = _REASONS[code]
        return self.stop_reason

    def frames(
        self,
        dt,
        until_time=None,
        collisions_per_disc=None,
        energy_fraction=None,
        max_events=None,
        events=True,
        buffer=1 << 16,
        frame_events=None,
        progress=None,
    ):
        """Yield a Frame now and every `dt` of simulated time until a stop
        condition (as in `run`), and a last Frame at the stop.

        With events=True each frame carries the collisions since the previous
        one. They are gathered through a buffer of `buffer` rows; a frame with
        more events than that is collected in several passes, so none is lost
        (memory grows with the events in one frame), unless `frame_events`
        is given: a frame then keeps at most about that many (beyond, in
        `buffer` steps, the run goes on unlogged) and counts the rest in
        `events_left_out`, so that an inelastic collapse within one frame
        cannot fill the memory. `stop_reason` says why the frames ended.
        """
        dt = float(dt)
        if not (dt > 0 and math.isfinite(dt)):
            raise ValueError(f"dt must be positive and finite, got {dt!r}")
        until_time, pair_target, ke_target, max_events = self._targets(
            until_time, collisions_per_disc, energy_fraction, max_events
        )
        log = empty_log(int(buffer) if events else 0)
        start = self.time
        yield self._frame(0, [])
        k = 1
        done = 0
        while True:
            t_frame = start + k * dt
            last = until_time is not None and t_frame >= until_time
            target = until_time if last else t_frame
            logged = []
            remaining = None if max_events is None else max_events - done
            before = self.pair_collisions + self.wall_collisions
            code, n_done = self._advance(target, pair_target, ke_target, remaining, log, logged, progress, frame_events)
            done += n_done
            left_out = self.pair_collisions + self.wall_collisions - before - sum(len(e.t) for e in logged)
            left_out = left_out if events else 0
            if code == engine.STOP_TIME and not last:
                yield self._frame(k, logged, left_out)
                k += 1
                continue
            self.stop_reason = _REASONS[code]
            yield self._frame(k, logged, left_out)
            return

    def _frame(self, index, logged, left_out=0):
        positions, velocities = self._discs()
        return Frame(
            index,
            self.time,
            positions,
            velocities,
            Events.concatenate(logged),
            self.masses,
            self.species,
            self.pair_collisions,
            left_out,
        )
