"""The README's animation: one episode's video (the eye with its plan beside the close-up) as a looping GIF.

    .venv/bin/python docs/figures/make_readme_animation.py [--task wipe] [--seed 5601] [--speed 3] [--out docs/figures/readme_wipe.gif]

Runs `icub_drake.run_episode(task, seed=seed, frames="cnn")` with its video into a temporary run folder,
then has the ffmpeg that imageio-ffmpeg ships turn ``episode.mp4`` into a GIF: its first and third panels
(the eye, the close-up of the workspace and the bin; the overview left out), `speed` times real time, 6
frames a second, 640 pixels wide, one 128-colour palette for the whole clip. Prints the caption.
"""

from __future__ import annotations

import argparse
import subprocess
import tempfile
from pathlib import Path


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", choices=("wipe", "sweep"), default="wipe", help="the episode's task (default: wipe)")
    parser.add_argument("--seed", type=int, default=5601, help="the episode's seed (default: 5601)")
    parser.add_argument("--speed", type=float, default=3.0, help="times real time (default: 3)")
    parser.add_argument("--out", default="docs/figures/readme_wipe.gif", help="the GIF (default: docs/figures/readme_wipe.gif)")
    args = parser.parse_args(argv)
    if not args.speed > 0:
        parser.error(f"--speed {args.speed}: expected a number > 0")
    import imageio_ffmpeg

    import icub_drake
    from icub_drake.io import write_atomic

    with tempfile.TemporaryDirectory() as tmp:
        run = Path(tmp) / "run"
        result = icub_drake.run_episode(args.task, seed=args.seed, frames="cnn", out=run, replay=False)
        gif = Path(tmp) / "clip.gif"
        filters = ("split[e][c];[e]crop=480:360:0:0[eye];[c]crop=480:360:960:0[close];[eye][close]hstack,"
                   f"setpts=PTS/{args.speed},fps=6,scale=640:-2:flags=lanczos,split[a][b];"
                   "[a]palettegen=max_colors=128:stats_mode=diff[p];[b][p]paletteuse=dither=bayer:bayer_scale=4")
        subprocess.run([imageio_ffmpeg.get_ffmpeg_exe(), "-v", "error", "-i", str(run / "episode.mp4"),
                        "-filter_complex", filters, "-loop", "0", str(gif)], check=True)
        write_atomic(args.out, gif.read_bytes())
    what = "ink removed" if args.task == "wipe" else "lentils in the bin"
    command = f".venv/bin/python docs/figures/make_readme_animation.py --task {args.task} --seed {args.seed}"
    print(f"A {args.task} (seed {args.seed}, the shipped network, {args.speed:g}× real time): left, the right eye "
          f"with the network's frames and the hand path; right, the close-up of the workspace and the bin. "
          f"{', '.join(f'{c:.0%}' for c in result.cleaned)} {what} after passes 1–{len(result.cleaned)}; "
          f"{Path(args.out).stat().st_size / 1e6:.1f} MB (`{command}`, icub_drake {icub_drake.__version__}).")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
