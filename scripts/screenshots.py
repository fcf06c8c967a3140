"""Pictures of each scene as a user first sees it: its recording at the
defaults opened in rerun's web viewer in headless Chromium, saved as
docs/figures/viewer-<scene>.png. Take them again whenever what a recording
shows changes (the README and docs/viewer.md show them).

    python scripts/screenshots.py                      # every scene (about 2 minutes)
    python scripts/screenshots.py --scene crater --out /tmp
"""

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

from gasviz.recording.webview import screenshot

SCENES = ("equilibrium", "mixture", "dissipation", "crater", "cooling")
ROOT = Path(__file__).resolve().parent.parent


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scene", choices=SCENES, action="append", help="only this scene (repeatable)")
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "figures", help="where the PNGs go")
    parser.add_argument("--settle", type=float, default=30.0, help="seconds the viewer gets to draw (default 30)")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as directory:
        for scene in args.scene or SCENES:
            path = Path(directory) / f"{scene}.rrd"
            subprocess.run(
                [sys.executable, "-m", "gasviz", scene, "--save", str(path)], check=True, capture_output=True
            )
            png = args.out / f"viewer-{scene}.png"
            screenshot(path, png, settle=args.settle)
            print(png, flush=True)


if __name__ == "__main__":
    main()
