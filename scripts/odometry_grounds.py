#!/usr/bin/env python3
"""The flow odometry over every real ground tile: `thicket odometry eval` for each tile of
DATA/aerial-forest (and the procedural ground) at 0.05, 0.1 and 0.2 m per pixel, on the
figure-8, walk and line paths, with and without de-rotation, and at 0.8 and 3 m over the
figure-8; one default configuration, under the clean camera (the table of docs/results.md)
or, with --profile realistic, under the realistic one (vignetting, exposure, noise, blur);
--set KEY=VALUE (repeatable) changes a setting of every run (odometry.flow.smooth_sigma_px=2).
Writes OUT/<run>/ (each eval's own folder; runs already there are kept, so an interrupted
sweep resumes), OUT/sweep.json (the profile and settings: a sweep with others refuses the
folder) and OUT/table.md.

usage: scripts/odometry_grounds.py [--thicket build/apps/thicket] [--data ../shared/data]
                                   [--out out/odometry-grounds] [--jobs 2] [--seconds 30]
                                   [--profile clean|realistic] [--set KEY=VALUE ...]
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys


def runs(tiles):
    for tile in tiles:
        for gsd in (0.05, 0.1, 0.2):
            for path in ("figure8", "walk", "line"):
                for derotate in (True, False):
                    if tile == "procedural" and gsd != 0.1:
                        continue  # the procedural ground has its own scale
                    yield (tile, gsd, path, 1.5, derotate)
        for height in (0.8, 3.0):
            yield (tile, 0.1, "figure8", height, True)


def name(run):
    tile, gsd, path, height, derotate = run
    base = os.path.basename(tile).split(".")[0]
    return f"{base}-{gsd:g}-{path}-{height:g}m" + ("" if derotate else "-norot")


def fly(args, run):
    tile, gsd, path, height, derotate = run
    out = os.path.join(args.out, name(run))
    if os.path.exists(os.path.join(out, "metrics.json")):
        return run, out, None
    height_key = "walk_height_m" if path == "walk" else "height_m"
    cmd = [args.thicket, "--quiet", "--seed", "1", "--out", out,
           "--set", f"experiment.odometry_eval.{height_key}={height}",
           "--set", f"render.camera.profile={args.profile}",
           *[a for kv in args.set for a in ("--set", kv)],
           "odometry", "eval", "--ground", tile, "--path", path,
           "--speed", "2", "--seconds", str(args.seconds), "--rate-hz", "120"]
    if tile != "procedural":
        cmd += ["--gsd-m", str(gsd)]  # the procedural ground has its own scale
    if not derotate:
        cmd.append("--no-derotation")
    p = subprocess.run(cmd, capture_output=True, text=True)
    return run, out, (p.stdout + p.stderr).strip() if p.returncode != 0 else None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--thicket", default="build/apps/thicket")
    ap.add_argument("--data", default="../shared/data")
    ap.add_argument("--out", default="out/odometry-grounds")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--seconds", type=float, default=30.0)
    ap.add_argument("--profile", choices=("clean", "realistic"), default="clean",
                    help="render.camera.profile of the downward camera (default clean)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="a setting for every run (repeatable), as thicket --set takes it")
    args = ap.parse_args()
    folder = os.path.join(args.data, "aerial-forest")
    if not os.path.isdir(folder):
        sys.exit(f"odometry_grounds: no folder {folder} (give --data)")
    tiles = sorted(os.path.join(folder, f) for f in os.listdir(folder)
                   if f.lower().endswith((".png", ".jpg", ".jpeg", ".tif", ".tiff")))
    todo = list(runs(tiles + ["procedural"]))
    os.makedirs(args.out, exist_ok=True)
    sweep = {"profile": args.profile, "set": args.set, "seconds": args.seconds}
    sweep_path = os.path.join(args.out, "sweep.json")
    if os.path.exists(sweep_path):
        with open(sweep_path) as f:
            if json.load(f) != sweep:
                sys.exit(f"odometry_grounds: {args.out} holds a sweep of other settings "
                         f"({sweep_path}); give another --out")
    else:
        with open(sweep_path, "w") as f:
            json.dump(sweep, f)
    results, failed = {}, []
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        for i, (run, out, error) in enumerate(pool.map(lambda r: fly(args, r), todo), 1):
            print(f"\r[{i}/{len(todo)}] {name(run):60s}", end="", file=sys.stderr, flush=True)
            if error:
                failed.append(f"{name(run)}: {error}")
                continue
            with open(os.path.join(out, "metrics.json")) as f:
                results[run] = json.load(f)
    print(file=sys.stderr)

    lines = ["| ground | m/px | path | height m | rpe_3s % | without de-rotation | ratio | "
             "drift % | features ok % | measured % | whole image % (ms p50) | longest gap s |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for run in todo:
        tile, gsd, path, height, derotate = run
        if not derotate or run not in results:
            continue
        m = results[run]
        off = results.get((tile, gsd, path, height, False))
        def pct(v):  # null: a run shorter than the 3 s window
            return "" if v is None else f"{v:.2f}"
        rpe, rpe_off = m["rpe_3s_pct"], off["rpe_3s_pct"] if off else None
        without = pct(rpe_off)
        ratio = f"{rpe_off / rpe:.1f}" if rpe_off is not None and rpe else ""
        whole = f"{m['whole_image_pct']:.1f}"
        if m["whole_image_pct"] > 0:
            whole += f" ({m['whole_image_ms_p50']:.2f})"
        lines.append(
            f"| {os.path.basename(tile)} | {gsd:g} | {path} | {height:g} | {pct(rpe)} | "
            f"{without} | {ratio} | {m['drift_pct']:.2f} | {m['features_ok_pct']:.1f} | "
            f"{m['measured_pct']:.1f} | {whole} | {m['longest_unmeasured_s']:.2f} |")
    table = "\n".join(lines) + "\n"
    tmp = os.path.join(args.out, f".table.md.tmp-{os.getpid()}")
    with open(tmp, "w") as f:
        f.write(table)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, os.path.join(args.out, "table.md"))
    print(table, end="")
    for line in failed:
        print("failed: " + line, file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
