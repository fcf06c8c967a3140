"""Named quality presets for every scene: `--quality draft|standard|precise`.

A preset sets the options that trade wall time for accuracy (disc count, stop
point, frames, t_c) to values measured in `gasviz tradeoff` (docs/tradeoffs.md);
an option given on the command line wins over the preset. `standard` is the
study's own sizes: the commands' defaults. The cost and error quoted for each
come from `python benchmarks/presets.py` on this 2-core machine (wall time of
the whole command with its recording; the error against its reference:
Maxwell for the gases, the spread over seeds for dissipation and the crater).
"""

QUALITIES = ("draft", "standard", "precise")

PRESETS = {
    # precise: 4 x the discs halve the sampling noise; 200 000 discs a frame would make the file 10 x larger.
    "equilibrium": {"draft": {"n": 5000, "collisions_per_disc": 10.0}, "standard": {},
                    "precise": {"n": 200_000, "box_every": 5}},
    "mixture": {"draft": {"n": 5000, "collisions_per_disc": 10.0}, "standard": {},
                "precise": {"n": 200_000, "box_every": 5}},
    "dissipation": {"draft": {"n": 1000}, "standard": {}, "precise": {"n": 16_000}},
    # The crater's spread over seeds is 3-5 % at any bed size (bed randomness, docs/tradeoffs.md), and
    # another bed size is another crater (the projectile scales with the bed's discs): the presets
    # keep the bed and change what is measured.
    "crater": {"draft": {"fps": 50.0, "box_every": 4}, "standard": {},
               "precise": {"tc": 1e-7, "fps": 800.0}},
}

# Measured cost and error of each preset (benchmarks/presets.py: wall time of the whole command, 1.2-1.5 s of
# which is starting Python and loading the compiled kernels; docs/tradeoffs.md has the rest).
MEASURED = {
    "equilibrium": {"draft": "1.8 s, 5 MB, KS distance from Maxwell 0.009",
                    "standard": "4.1 s, 62 MB, KS 0.0034",
                    "precise": "9.7 s, 45 MB, KS 0.0015"},
    "mixture": {"draft": "1.6 s, 5 MB, |T heavy / T light - 1| 0.016",
                "standard": "4.0 s, 53 MB, 0.010",
                "precise": "10 s, 38 MB, 0.008"},
    "dissipation": {"draft": "2.0 s, 2.0 MB, spread of the final T ratio over seeds 0.06",
                    "standard": "2.0 s, 4.3 MB, 0.040",
                    "precise": "2.4 s, 14 MB, 0.016"},
    "crater": {"draft": "1.4 s, 0.3 MB, energy curve between frames off by 1.4 %",
               "standard": "1.4 s, 1.2 MB, 0.6 %, t_c shifts the crater 0.8 %",
               "precise": "1.7 s, 3.0 MB, 0.2 %, t_c 0.4 %; the spread over seeds is 3-4 % in all three"},
}


def preset_help(scene):
    return "; ".join(f"{quality}: {', '.join(f'{k} {v:g}' for k, v in PRESETS[scene][quality].items()) or 'the study'}"
                     f" ({MEASURED[scene][quality]})" for quality in QUALITIES) + ". Options given override it"
