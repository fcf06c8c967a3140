"""What a finished run says on the terminal: its summary (docs/summary.md) in
lines a reader takes in at a glance. Each run's line says where it started
and stopped, why, and at what speed, then its energy, the changes made to it
(and those not made, and why), each species from its start to its end, and
what the scene is about: the distance from Maxwell-Boltzmann beside the
sampling noise, the temperature ratio, the crater, the cooling state beside
theory with each measure's spread. Warnings name the run they belong to.

The lines are plain text: whatever a summary holds (a file's name, a scene
file's [physics] table) is printed as it is, never read as markup."""

WARNING = "Warning: "

# Why a run stopped, in words (the summary's stop_reason).
STOPPED = {
    "time": "at its end time",
    "collisions_per_disc": "at its collisions per disc",
    "energy_fraction": "at its share of the energy left",
    "max_events": "at its max_events",
    "event_budget": "on the event budget",
    "no_events": "with nothing left to happen (every disc at rest)",
    "stalled": "stalled",
    "interrupted": "interrupted",
    "stop_frame": "at the frame its session was stopped at",
    "round_off": "at round-off",
    "frame_budget": "on the frame budget",
}
DEFAULT_ADVICE = "Give the TC model a contact time (tc) to run through it."


def lines(result, collapse_advice=DEFAULT_ADVICE):
    """The report of a summary `result`, as plain lines; `collapse_advice` says what to do about an
    inelastic collapse in the command that ran (the option, or the change, that sets t_c)."""
    out = []
    several = len(result["runs"]) > 1
    for run in result["runs"]:
        out += run_lines(run, result["scene"], run["name"] if several else None, collapse_advice)
    if "recording" in result:
        out += recording_lines(result)
    states = [run["final_state"] for run in result["runs"] if "final_state" in run]
    if states:
        out.append(
            f"final state: {', '.join(states)} (continue from it with initial_state in a scene file, or "
            f"sim.Simulation.load)"
        )
    return out


def run_lines(run, scene, name, collapse_advice):
    title = f"{scene} {name}" if name else scene
    where = f"{name}: " if name else ""
    start = run["start"]
    resumed = start["events"] > 0
    began = (
        f"from the saved state at t = {start['simulated_time']:.4g} ({start['pair_collisions']:,} pair "
        f"collisions before), "
        if resumed
        else ""
    )
    more = " more" if resumed else ""
    reason = run["stop_reason"]
    out = [
        f"{title}: {began}stopped {STOPPED.get(reason, 'on ' + reason)} at t = {run['simulated_time']:.4g} "
        f"after {run['pair_collisions']:,}{more} pair collisions ({run['collisions_per_disc']:.1f} per disc) and "
        f"{run['events']:,} events in {run['wall_time']:.2f} s: {run['pair_collisions_per_second'] / 1e6:.2f} M "
        f"pair collisions/s" + (" with the recording" if run["recording_time"] else "")
    ]
    if reason == "event_budget":
        out.append(
            f"{WARNING}{where}the run was stopped after {run['event_budget']:,} events, the event budget (100,000 "
            f"a disc, at least 10 million): a guard against a run that never ends, such as discs bouncing for ever "
            f"with ever less speed at ever larger times. It stopped before its own stop rule: what follows is of "
            f"a run cut short"
        )
    if "stop_note" in run:
        out.append(f"  stopped by the scene itself: {run['stop_note']}")
    energy = run["energy"]
    change = f" ({energy['fraction'] - 1:+.3e} relative)" if energy["fraction"] is not None else ""
    out.append(f"kinetic energy {energy['initial']:.6g} -> {energy['final']:.6g}{change}")
    out += change_lines(run, where)
    for species, entry in run["species"].items():
        out.append("  " + species_line(species, entry))
    for species, distance in run.get("maxwell", {}).items():
        out.append("  " + maxwell_line(species, distance, run["kT"]))
    if "temperature_ratio" in run:
        ratio = run["temperature_ratio"]
        out.append(
            "  heavy / light temperature: "
            + (f"{ratio:.4f}" if ratio is not None else "undefined (the light discs are at rest)")
        )
    if "crater" in run:
        out += crater_lines(run)
    if "cooling" in run:
        out += cooling_lines(run["cooling"], run["discs"])
    if "atmosphere" in run:
        out += atmosphere_lines(run["atmosphere"])
    if "brazil_nut" in run:
        b = run["brazil_nut"]
        out.append(
            f"  the intruder's top reached the bed's surface at t = {b['rise_time']:.4g} ({b['rise_cycles']:.3g} "
            f"cycles of the floor); from then on its centre stood on average at {b['height_after_rise']:.2f} of "
            f"the surface's height above the floor"
            if b["risen"]
            else f"  the intruder did not reach the bed's surface: its centre ended at {b['final_height']:.2f} of "
            f"the surface's height above the floor"
        )
    if "collapse" in run:
        c = run["collapse"]
        out.append(
            f"{WARNING}{where}inelastic collapse at t = {c['simulated_time']:.4g} ({c['sign']}): a cluster "
            f"colliding ever faster at almost one instant; what comes after is not physics. {collapse_advice}"
        )
    return out


def change_lines(run, where):
    """The changes made to a run, one a line, and those never made, each a warning saying why."""
    out = [
        f"  change at t = {c['time']:.6g}: {c['what']} {c['from']:.6g} -> {c['to']:.6g}" for c in run.get("changes", ())
    ]
    for c in run.get("changes_not_made", ()):
        what = next(key for key in c if key not in ("at", "why"))
        due = f" (due at t = {c['at']:.6g})" if c["at"] is not None else ""
        out.append(f"{WARNING}{where}change not made: {what} = {c[what]}{due}: {c['why']}")
    return out


def spread(value, error, digits=3):
    """`value`, with ± its error where there is one."""
    return f"{value:.{digits}f}" + (f" ± {error:.2g}" if error is not None else "")


def cooling_lines(c, discs):
    """A cooling gas against theory: its box against L_c, Haff's rate, a2, the temperature ratio, the shear
    wave; each measure with its standard error from the run's own frames (batch means), and what one run
    of so few discs or frames cannot tell."""
    asked = f", asked {c['asked_size']:g}: the box holds a whole number of discs" if "asked_size" in c else ""
    out = [
        f"  box {c['box_over_critical']:.3g} critical lengths wide (L_c = {c['critical_length']:.4g} diameters{asked})"
    ]
    if "measured_before" in c:
        first = c["measured_before"]
        out.append(
            f"  measured up to the first change (t = {first['time']:.6g}, {first['what']}): theory is the "
            f"starting gas's, and the gas after it is another"
        )
    if "cooling_rate_over_theory" in c:
        errors = c.get("a2_error", {})
        a2 = ", ".join(f"{name} {spread(value, errors.get(name))}" for name, value in c["a2"].items())
        sonine = f" (Sonine: {c['sonine_a2']:.3f})" if "sonine_a2" in c else ""
        out.append(
            f"  homogeneous over {c['homogeneous_frames']} frames: cooling rate "
            f"{spread(c['cooling_rate_over_theory'], c.get('cooling_rate_error'))} of Enskog's; a2 {a2}{sonine}"
        )
        if "temperature_ratio" in c:
            t = c["temperature_ratio"]
            out.append(
                f"  temperature ratio {spread(t['measured'], t.get('error'), 4)} (Garzó and Dufty: {t['theory']:.4f})"
            )
        out.append(
            "  (± : standard errors from this run's frames, by batch means; seeds spread about as much: "
            "docs/study.md gives these measures over many seeds)"
        )
    else:
        out.append(
            f"  homogeneous over {c['homogeneous_frames']} frames: too few to fit Haff's law (3 or more after the "
            f"first 10 collisions per disc, before the shear wave stands 3 times above its noise). More frames: "
            f"--frames; a longer homogeneous stretch: a box below 1 critical length (--size)"
        )
    shear = c["shear"]
    growth = ""
    if shear["growth"] is not None and shear["growth_theory"] > 0:
        growth = (
            f", growing {shear['growth']:.3f} per ln(T0 / T) (theory {shear['growth_theory']:.3f}; one wave's growth "
            f"varies from seed to seed by tens of per cent: compare a few with --seed)"
        )
    out.append(
        f"  longest shear wave up to {shear['largest']:.3g} x its noise{growth}; density variance up "
        f"{c['density_variance_rise']:.3g} x"
    )
    if discs < 100:
        out.append(
            f"  {discs} discs: each frame's a2 carries a sampling noise of 1/sqrt(N) = {discs**-0.5:.2f}, and a gas "
            f"this small departs from the theory of a large one (docs/study.md)"
        )
    return out


def atmosphere_lines(a):
    """An atmosphere's profiles against theory (elastic), or where its densest layer floats (inelastic)."""
    out = [
        f"  {a['layers']:.3g} layers, scale height {a['scale_height']:.3g}: packing {a['floor_packing']:.3g} at "
        f"the floor, centre of mass at {a['height']:.4g}"
        + (f" (hydrostatics: {a['theory_height']:.4g})" if "theory_height" in a else "")
        + f", averaged over {a['frames_averaged']} frames"
    ]
    if "density_deviation" in a:
        d = a["density_deviation"]
        low, high = a["compared_heights"]
        out.append(
            f"  density from {low:.3g} to {high:.3g}: within {d['henderson']:.2%} of Henderson's hydrostatics, "
            f"{d['barometric']:.2%} of the barometric law (fitted scale height {a['fitted_scale_height']:.4g}); "
            f"temperature within {a['temperature_deviation']:.2%} of the floor's"
        )
    else:
        state = "a Leidenfrost state: " if a["leidenfrost"] else ""
        out.append(
            f"  {state}densest layer at {a['densest_height']:.3g} (the floor's density "
            f"{a['floor_over_densest']:.2f} of it), temperature {a['temperature_at_floor']:.3g} at the floor, "
            f"{a['temperature_at_densest']:.3g} there"
        )
    return out


def species_line(name, entry):
    """A group from its start to its end: temperature and mean speed; a single disc: speed and kinetic energy."""
    start, end = entry["start"], entry["end"]
    if not start:
        return f"{name}: {entry['discs']:,} discs added as it ran"
    if "speed" in start and "speed" in end:
        return (
            f"{name}: one disc, speed {start['speed']:.4g} -> {end['speed']:.4g}, kinetic energy "
            f"{start['kinetic_energy']:.4g} -> {end['kinetic_energy']:.4g}"
        )
    # One disc at one end and a group at the other (discs added or removed): its energy is their mean.
    start, end = (
        {
            "temperature": side.get("temperature", side.get("kinetic_energy")),
            "mean_speed": side.get("mean_speed", side.get("speed")),
        }
        for side in (start, end)
    )
    who = f"{entry['discs']:,} discs" if name == "discs" else f"{name}: {entry['discs']:,} discs"
    return (
        f"{who}, temperature (mean kinetic energy) {start['temperature']:.4g} "
        f"-> {end['temperature']:.4g}, mean speed {start['mean_speed']:.4g} -> {end['mean_speed']:.4g}"
    )


def maxwell_line(name, distance, kT):
    """A species' distance from the Maxwell law beside what sampling noise alone gives."""
    verdict = (
        "within the sampling noise"
        if distance["p_value"] >= 0.01
        else "beyond the sampling noise: not Maxwellian (yet)"
    )
    who = "" if name == "discs" else f"{name}: "
    return (
        f"{who}distance from Maxwell-Boltzmann at kT = {kT:.4g}: KS {distance['ks']:.2g}; exact "
        f"samples of the law give {distance['noise']:.2g} ± {distance['noise_std']:.1g} (p = "
        f"{distance['p_value']:.2g}): {verdict}"
    )


def crater_lines(run):
    c, p = run["crater"], run["parameters"]
    radii = "radius" if p["threshold"] == 1 else "radii"
    out = [
        f"crater: {c['size']:,} bed discs displaced by more than {p['threshold']:g} bed {radii}, depth "
        f"{c['depth']:.3g}, excavated area {c['area']:.3g}; {run['tc_elastic']:,} collisions made elastic by "
        f"the TC model"
    ]
    if c.get("impact"):
        out.append(
            f"impact on the settled bed at speed {c['impact']['speed']:.3g}: Froude number v^2 / (g D) "
            f"{c['impact']['froude']:.3g}"
        )
    if c["reached_floor"]:
        out.append(
            f"{WARNING}the projectile came within {max(c['floor_clearance'], 0.0):.2g} of its radii of the "
            f"box's floor: the floor, not only the bed, stopped it. A deeper bed keeps the crater the bed's: "
            f"--bed-depth, with --n raised in proportion to keep the discs' size"
        )
    return out


def recording_lines(result):
    r = result["recording"]
    engine = sum(run["engine_time"] for run in result["runs"])
    worked = (
        f"the recorder worked {r['recorder_cpu_time']:.2g} s of CPU beside the engine's {engine:.2g} s, "
        if ("recorder_cpu_time" in r)
        else ""
    )
    out = [
        f"recording: {r['path']}, {r['frames']} frames, {r['bytes'] / 1e6:.1f} MB; {worked}the run waited "
        f"{r['added_time']:.2g} s for it, and loading rerun, opening and closing it took "
        f"{r.get('loading_time', 0.0) + r['opening_time'] + r['closing_time']:.2g} s. Where the machine's second "
        f"core is busy, the recorder's work slows the engine too: the same command with --no-save shows how much"
    ]
    if r["frames_beyond_timeline"]:
        out.append(
            f"{WARNING}the last {r['frames_beyond_timeline']} frames came after t = 9.2e9, where the "
            f"recording's sim_time timeline ends: they are on its frame timeline alone"
        )
    return out
