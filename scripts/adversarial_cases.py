#!/usr/bin/env python3
"""Re-creates the cases of issue 19 (bad input, full disks, kills) against a thicket binary and
prints their outcomes as a markdown table: exit status, seconds, the first line of the message,
and what was left behind in the case's output folder.

usage: scripts/adversarial_cases.py [--thicket build/apps/thicket] [--work DIR] [--full-disk]

--full-disk also runs the full-disk cases in a 2 MB tmpfs (needs root to mount one); without
it they are listed as skipped (tests/apps/full_disk_cli_test.cc runs them under RLIMIT_FSIZE).
"""
import argparse
import os
import signal
import struct
import subprocess
import sys
import tempfile
import time
from pathlib import Path

TIMEOUT_S = 60
HIL = ["fly", "--distance", "1", "--scenario", "uav-hardware-in-the-loop"]


def write(path, data):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(data if isinstance(data, bytes) else data.encode())
    return str(path)


def leftovers(room):
    if not room.exists():
        return "-"
    names = sorted(p.name for p in room.iterdir() if not p.name.startswith("filler"))
    return ", ".join(names) if names else "(empty)"


def damaged(room):
    """Files under `room` that a failed write may have left: empty ones and temporaries."""
    if not room.exists():
        return []
    return sorted(str(p.relative_to(room)) for p in room.rglob("*")
                  if ".tmp-" in p.name or (p.is_file() and p.stat().st_size == 0))


class Cases:
    def __init__(self, thicket, work):
        self.thicket, self.work, self.rows = thicket, work, []

    def run(self, section, name, args, room=None, expect=2, says=None, env=None,
            timeout=TIMEOUT_S):
        """Runs `thicket --quiet ARGS`; the outcome is ok when the exit status is `expect`, the
        message holds `says` (when given) and nothing empty or temporary is left in `room`."""
        t0 = time.time()
        try:
            p = subprocess.run([self.thicket, "--quiet"] + args, capture_output=True, text=True,
                               errors="replace", timeout=timeout, env=env)
            code, text = p.returncode, (p.stderr + p.stdout).strip()
        except subprocess.TimeoutExpired:
            code, text = "timeout", f"no answer in {timeout} s"
        seconds = time.time() - t0
        first = text.splitlines()[0] if text else ""
        first = first.replace("|", "\\|")[:110]
        if says is None and expect == 2:
            says = "thicket: error: "  # thicket's own refusal, not a mistyped flag
        ok = code == expect and (says is None or says in text)
        left = leftovers(room) if room is not None else ""
        bad = damaged(room) if room is not None else []
        if bad:
            ok, left = False, left + "; DAMAGED: " + ", ".join(bad)
        self.rows.append((section, name, code, f"{seconds:.1f}", first, left,
                          "ok" if ok else "NOT OK"))
        return code, text

    def note(self, section, name, outcome, ok=True, left=""):
        self.rows.append((section, name, "", "", outcome, left, "ok" if ok else "NOT OK"))

    def table(self):
        out = ["| § | case | exit | s | message (first line) | left in its output folder | verdict |",
               "|---|---|---|---|---|---|---|"]
        out += ["| " + " | ".join(str(c) for c in r) + " |" for r in self.rows]
        return "\n".join(out)


def section1(c, w):
    pair = w / "pair"
    import zlib

    def png_gray(path, width, height, value):
        raw = b"".join(b"\x00" + bytes([value]) * width for _ in range(height))
        def chunk(tag, data):
            return (struct.pack(">I", len(data)) + tag + data +
                    struct.pack(">I", zlib.crc32(tag + data) & 0xffffffff))
        png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)) +
               chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
        return write(path, png)

    left, right = png_gray(pair / "l.png", 64, 48, 90), png_gray(pair / "r.png", 64, 48, 90)
    calib = write(pair / "calib.txt", "cam0=[50 0 32; 0 50 24; 0 0 1]\ndoffs=0\nbaseline=100\n"
                  "width=64\nheight=48\nndisp=50000\n")
    room = w / "s1"
    room.mkdir()
    c.run("1", "stereo, calib ndisp 50000", ["stereo", "--left", left, "--right", right,
          "--calib", calib, "--out", str(room / "out")], room)
    for flag, value in [("--distance", "inf"), ("--distance", "1e308"), ("--speed", "1e-300")]:
        c.run("1", f"fly {flag} {value}", ["fly", flag, value, "--out", str(room / "fly")], room)
    plan = write(w / "plan_inf.yml", "name: t\nseeds: 1\nsettings: {sim.flight.distance_m: .inf}\n"
                 "conditions:\n  - {name: a, perception: known-obstacles}\n")
    c.run("1", "plan distance_m: .inf", ["experiment", "--no-plots", "--plan", plan, "--out",
          str(room / "exp")], room)
    c.run("1", "odometry eval --speed 1e308", ["--out", str(room / "odo"), "odometry", "eval",
          "--speed", "1e308"], room)
    ply = write(w / "junk.ply", "ply\nformat binary_little_endian 1.0\nelement junk "
                "18446744073709551615\nelement vertex 1\nproperty float x\nproperty float y\n"
                "property float z\nend_header\n")
    c.run("1", "PLY element junk 2^64-1", HIL + ["--virtual-obstacles", ply, "--out",
          str(room / "ply")], room, says="junk.ply")
    ply10 = write(w / "junk10.ply", "ply\nformat binary_little_endian 1.0\nelement junk "
                  "10000000000\nelement vertex 1\nproperty float x\nproperty float y\n"
                  "property float z\nend_header\n")
    c.run("1", "PLY element junk 1e10", HIL + ["--virtual-obstacles", ply10, "--out",
          str(room / "ply")], room, says="junk10.ply")
    for label, line in [("dbh 1e5 m", "5,0,1e5,"), ("height 1e5 m", "5,0,0.3,1e5"),
                        ("dbh 1e4 m", "5,0,1e4,"), ("dbh 50 m (CSV above the world file's 10)",
                                                    "5,0,50,")]:
        csv = write(w / "stem.csv", "x_m,y_m,dbh_m,height_m\n" + line + "\n")
        c.run("1", f"stem map {label}: fly", ["fly", "--distance", "1", "--stem-map", csv,
              "--out", str(room / "fly")], room)
    big = bytearray(b"ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
                    b"property float y\nproperty float z\nend_header\n")
    big += struct.pack("<fff", 5.0, 2147483648.0, 1.0)
    plyy = write(w / "far.ply", bytes(big))
    c.run("1", "PLY point y = 2147483648", HIL + ["--virtual-obstacles", plyy, "--out",
          str(room / "ply")], room, says="far.ply")
    for extent in ["[0, 0, .inf, 10]", "[-1e308, 0, 10, 10]", "[0, 0, 1e308, 10]"]:
        wf = write(w / "w.yml", f"format: 1\nextent_m: {extent}\nstems:\n  - [1, 5, 0, 0.3, 0]\n")
        c.run("1", f"world show extent {extent}", ["world", "show", "--world", wf, "--out",
              str(room / "o.png")], room)
    csv = write(w / "ok.csv", "x_m,y_m,dbh_m\n5,0,0.3\n8,2,0.4\n")
    for px in ["1e6", "inf"]:
        c.run("1", f"world show --px-per-m {px}", ["world", "show", "--stem-map", csv,
              "--px-per-m", px, "--out", str(room / "o.png")], room)
    data = w / "data"
    c.run("1", "(setup) dataset generate --frames 2", ["--seed", "4", "--set",
          "sim.dataset.frames_per_world=2", "dataset", "generate", "--frames", "2", "--out",
          str(data)], expect=0)
    (data / "tree_classifier.yml").write_bytes(b"")
    c.run("1", "depth train, empty tree_classifier.yml", ["depth", "train", "--data", str(data),
          "--out", str(room / "m.yml")], room)
    afile = write(room / "a_file", "x")
    plan_ok = write(w / "plan.yml", "name: t\nseeds: 1\nsettings: {sim.flight.distance_m: 1}\n"
                    "conditions:\n  - {name: a, perception: known-obstacles}\n")
    c.run("1", "experiment --out an existing file", ["experiment", "--no-plots", "--plan", plan_ok,
          "--out", afile], room)
    ro = w / "readonly"
    ro.mkdir()
    ro.chmod(0o555)
    if os.geteuid() == 0:
        c.note("1", "experiment --out a read-only folder", "skipped: root writes anywhere "
               "(tests/apps run it as a user where they can)")
    else:
        c.run("1", "experiment --out a read-only folder", ["experiment", "--no-plots", "--plan",
              plan_ok, "--out", str(ro / "exp")], ro)
    Path(afile).unlink()


def section2(c, w, full_disk):
    room = w / "s2"
    room.mkdir()
    plan = write(w / "plan2.yml", "name: t\nseeds: 1\nsettings: {sim.flight.distance_m: 1}\n"
                 "conditions:\n  - {name: a, perception: known-obstacles}\n"
                 "  - {name: b, perception: known-obstacles, stem_map_path: " +
                 write(w / "nan.csv", "x_m,y_m,dbh_m\n5,0,nan\n") + "}\n")
    c.run("2", "plan: 2nd condition's stem map has a nan dbh", ["experiment", "--no-plots",
          "--plan", plan, "--out", str(room / "exp")], room)
    plan = write(w / "plan3.yml", "name: t\nseeds: 1\nsettings: {sim.flight.distance_m: 1}\n"
                 "conditions:\n  - {name: a, perception: known-obstacles}\n"
                 "  - {name: b, scenario: uav-hardware-in-the-loop}\n")
    c.run("2", "plan: hardware-in-the-loop without virtual_obstacles_path", ["experiment",
          "--no-plots", "--plan", plan, "--out", str(room / "exp")], room)
    csv = write(room / "in.csv", "x_m,y_m,dbh_m\n5,0,0.3\n")
    before = Path(csv).read_bytes()
    code, _ = c.run("2", "world import --stem-map F --out F", ["world", "import", "--stem-map", csv,
                    "--out", csv], room)
    if Path(csv).read_bytes() != before:
        c.note("2", "... its input after the refusal", "overwritten", ok=False)
    Path(csv).unlink()
    other = room / "other"
    other.mkdir()
    write(other / "notes.txt", "mine")
    c.run("2", "experiment --out an unrelated non-empty folder", ["experiment", "--no-plots",
          "--plan", write(w / "p.yml", "name: t\nseeds: 1\nsettings: {sim.flight.distance_m: 1}\n"
                          "conditions:\n  - {name: a, perception: known-obstacles}\n"),
          "--out", str(other)], other)
    # SIGINT / SIGTERM on fly.
    for sig in (signal.SIGINT, signal.SIGTERM):
        sroom = w / f"sig{int(sig)}"
        sroom.mkdir()
        p = subprocess.Popen([c.thicket, "--quiet", "fly", "--distance", "100000", "--out",
                              str(sroom / "flight")], stderr=subprocess.DEVNULL)
        tmp = sroom / f".flight.tmp-{p.pid}"
        for _ in range(600):
            if tmp.exists():
                break
            time.sleep(0.05)
        p.send_signal(sig)
        p.wait()
        left = leftovers(sroom)
        c.note("2", f"{signal.Signals(sig).name} during fly", f"ended by the signal ({p.returncode})",
               ok=left == "(empty)", left=left)
    # kill -9 of dataset generate, then a run into the same --out.
    kroom = w / "kill9"
    kroom.mkdir()
    for _ in range(3):
        p = subprocess.Popen([c.thicket, "--quiet", "--seed", "4", "dataset", "generate",
                              "--frames", "200", "--out", str(kroom / "data")],
                             stderr=subprocess.DEVNULL)
        time.sleep(3)
        p.kill()
        p.wait()
    killed = leftovers(kroom)
    c.run("2", f"dataset generate after 3 x kill -9 (left: {killed})", ["--seed", "4", "--set",
          "sim.dataset.frames_per_world=2", "dataset", "generate", "--frames", "2", "--out",
          str(kroom / "data")], kroom, expect=0)
    if not full_disk:
        c.note("2", "full disk (2 MB tmpfs) cases", "skipped (--full-disk, as root)")
        return
    disk = w / "disk"
    disk.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=2m", "tmpfs", str(disk)]).returncode:
        c.note("2", "full disk (2 MB tmpfs) cases", "cannot mount a tmpfs", ok=False)
        return
    try:
        write(disk / "filler", b"\0" * (2 * 1024 * 1024 - 40 * 1024))  # 40 KB left
        pair = w / "pair"
        base = ["--left", str(pair / "l.png"), "--right", str(pair / "r.png")]
        calib = write(w / "calib_ok.txt", "cam0=[50 0 32; 0 50 24; 0 0 1]\ndoffs=0\n"
                      "baseline=100\nwidth=64\nheight=48\nndisp=16\n")
        write(disk / "filler2", b"\0" * (30 * 1024))  # 10 KB left: smaller than a disparity.pfm
        c.run("2", "full disk: stereo", ["stereo"] + base + ["--calib", calib, "--out",
              str(disk / "stereo")], disk)
        (disk / "filler2").unlink()
        c.run("2", "full disk: experiment", ["experiment", "--no-plots", "--plan",
              str(w / "p.yml"), "--out", str(disk / "exp")], disk)
        c.run("2", "full disk: library build", ["library", "build", "--out",
              str(disk / "lib.yml")], disk)
        c.run("2", "full disk: render", ["render", "--stem-map", str(w / "ok.csv"), "--out",
              str(disk / "render")], disk)
        c.run("2", "full disk: odometry eval", ["--out", str(disk / "odo"), "odometry", "eval",
              "--seconds", "2"], disk)
        (disk / "filler").unlink()
        c.run("2", "room again: experiment into the same --out", ["experiment", "--no-plots",
              "--plan", str(w / "p.yml"), "--out", str(disk / "exp")], disk, expect=0)
    finally:
        subprocess.run(["umount", str(disk)])


def section3(c, w):
    room = w / "s3"
    room.mkdir()
    for seed in ["-1", "1e23"]:
        c.run("3", f"--seed {seed}", ["--seed", seed, "world", "generate", "--extent", "10x10",
              "--out", str(room / "w.yml")], room)
    for flag in ["--speed", "--distance"]:
        c.run("3", f"fly {flag} 0", ["fly", flag, "0", "--out", str(room / "fly")], room)
    csv = write(w / "ok.csv", "x_m,y_m,dbh_m\n5,0,0.3\n8,2,0.4\n")
    for px in ["-1", "nan"]:
        c.run("3", f"world show --px-per-m {px}", ["world", "show", "--stem-map", csv,
              "--px-per-m", px, "--out", str(room / "o.png")], room)
    wf = write(w / "wnan.yml", "format: 1\nextent_m: [.nan, 0, 10, 10]\nstems:\n  - [1, 5, 0, 0.3, 0]\n")
    c.run("3", "extent_m: [.nan, ...]", ["world", "show", "--world", wf, "--out",
          str(room / "o.png")], room)
    cfg = write(w / "dup.yml", "sim:\n  flight:\n    distance_m: 5\n    distance_m: 6\n")
    c.run("3", "config with a duplicate key", ["--config", cfg, "config", "dump"])
    cfg = write(w / "two.yml", "sim:\n  flight:\n    distance_m: 5\n---\nsim: {}\n")
    c.run("3", "config with a second document", ["--config", cfg, "config", "dump"])
    ply = bytearray(b"ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
                    b"property float y\nproperty float z\nend_header\n")
    ply += struct.pack("<ffffff", 5, 0, 1, 6, 0, 1)
    c.run("3", "PLY vertex count below its data", HIL + ["--virtual-obstacles",
          write(w / "more.ply", bytes(ply)), "--out", str(room / "fly")], room, says="more.ply")
    nanply = write(w / "nan.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                   "property float y\nproperty float z\nend_header\n5 0 1\nnan 0 1\n")
    c.run("3", "PLY vertex with nan", HIL + ["--virtual-obstacles", nanply, "--out",
          str(room / "fly")], room, says="nan.ply")
    gt = struct.pack("<ff", 1.5, -2.0)
    pfm_tail = write(w / "tail.pfm", b"Pf\n2 1\n-1\n" + gt + b"xx")
    pfm_crlf = write(w / "crlf.pfm", b"Pf\r\n2 1\r\n-1\r\n" + gt)
    pfm_ok = write(w / "ok.pfm", b"Pf\n2 1\n-1\n" + gt)
    c.run("3", "PFM with trailing bytes", ["stereo", "eval", "--disparity", pfm_tail, "--gt",
          pfm_ok, "--out", str(room / "e.json")], room)
    code, text = c.run("3", "PFM with CRLF header (read exactly)", ["stereo", "eval",
                       "--disparity", pfm_crlf, "--gt", pfm_ok, "--out", str(room / "e.json")],
                       room, expect=0)
    (room / "e.json").unlink(missing_ok=True)
    big = write(w / "tall.csv", "x_m,y_m,dbh_m,height_m\n5,0,0.3,199\n")
    c.run("3", "(round trip) world import height 199 m", ["world", "import", "--stem-map", big,
          "--out", str(room / "w.yml")], room, expect=0)
    c.run("3", "(round trip) its world file read back", ["world", "show", "--world",
          str(room / "w.yml"), "--out", str(room / "o.png")], room, expect=0)
    for p in room.iterdir():
        p.unlink()
    c.run("3", "world generate height_base_m=1e308", ["--set", "world.tree.height_base_m=1e308",
          "world", "generate", "--extent", "10x10", "--out", str(room / "w.yml")], room)


def section4(c, w):
    room = w / "s4"
    room.mkdir()
    ok = write(w / "ok.pfm", b"Pf\n2 1\n-1\n" + struct.pack("<ff", 1.5, -2.0))
    for label, header in [("zero scale", b"Pf\n2 1\n0\n"), ("zero width", b"Pf\n0 1\n-1\n"),
                          ("wrong magic (binary)", b"\x89PNG\x01\x02\n2 1\n-1\n")]:
        bad = write(w / "bad.pfm", header + struct.pack("<ff", 1.5, -2.0))
        c.run("4", f"PFM {label}", ["stereo", "eval", "--disparity", bad, "--gt", ok, "--out",
              str(room / "e.json")], room)
    wf = write(w / "type.yml", "format: 1\nextent_m: [0, 0, 10, 10]\nstems: 7\n")
    c.run("4", "world YAML type error", ["world", "show", "--world", wf, "--out",
          str(room / "o.png")], room)
    c.run("4", "out of range states the range", ["--set", "sim.flight.distance_m=-1", "fly",
          "--out", str(room / "fly")], room)
    c.run("4", "a folder where a file is expected", ["world", "show", "--world", str(w), "--out",
          str(room / "o.png")], room)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--thicket", default="build/apps/thicket")
    ap.add_argument("--work", help="scratch folder (default: a new temporary one)")
    ap.add_argument("--full-disk", action="store_true", help="mount a 2 MB tmpfs (root)")
    a = ap.parse_args()
    thicket = str(Path(a.thicket).resolve())
    if not os.access(thicket, os.X_OK):
        sys.exit(f"adversarial_cases.py: no thicket binary at {a.thicket} (build it, or --thicket)")
    work = Path(a.work or tempfile.mkdtemp(prefix="thicket_adversarial_"))
    work.mkdir(parents=True, exist_ok=True)
    if any(work.iterdir()):
        sys.exit(f"adversarial_cases.py: {work} is not empty")
    c = Cases(thicket, work)
    for step in (section1, lambda c, w: section2(c, w, a.full_disk), section3, section4):
        step(c, work)
        print(f"... {len(c.rows)} cases", file=sys.stderr)
    print(c.table())
    bad = sum(1 for r in c.rows if r[-1] != "ok")
    print(f"\n{len(c.rows)} cases, {bad} not as expected", file=sys.stderr)
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
