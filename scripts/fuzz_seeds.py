#!/usr/bin/env python3
"""Seed corpora for the libFuzzer targets (tests/fuzz), made from the repository's own files.

  scripts/fuzz_seeds.py OUT_DIR     writes OUT_DIR/<target>/<seed> for every target

Meshes: a 300-face patch of robots/cow/cow.obj written as OBJ, OFF, ASCII and binary STL and
ASCII / binary little- and big-endian PLY, plus the first 16 kB of each robot's body.obj.
TOML: robots/**/robot.toml and templates (robot), examples/**/*.toml (scenario). CSV:
examples/**/*.csv. PNG: the golden images under tests/golden (the small ones).
"""
import pathlib
import shutil
import struct
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent


def mesh_patch(obj_path, faces_wanted=300):
    verts, faces = [], []
    for line in obj_path.read_text().splitlines():
        tok = line.split()
        if not tok:
            continue
        if tok[0] == "v":
            verts.append(tuple(float(t) for t in tok[1:4]))
        elif tok[0] == "f" and len(faces) < faces_wanted:
            faces.append([int(t.split("/")[0]) - 1 for t in tok[1:4]])
    used = sorted({i for f in faces for i in f})
    remap = {old: new for new, old in enumerate(used)}
    return [verts[i] for i in used], [[remap[i] for i in f] for f in faces]


def write_meshes(out, v, f):
    (out / "obj").mkdir(parents=True, exist_ok=True)
    obj = "".join(f"v {x:.6g} {y:.6g} {z:.6g}\n" for x, y, z in v)
    obj += "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in f)
    (out / "obj" / "cow_patch.obj").write_text(obj)
    (out / "obj" / "quad_neg.obj").write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf -4/1/1 -3/2 -2 -1\n")

    (out / "off").mkdir(parents=True, exist_ok=True)
    off = f"OFF\n# cow patch\n{len(v)} {len(f)} 0\n"
    off += "".join(f"{x:.6g} {y:.6g} {z:.6g}\n" for x, y, z in v)
    off += "".join(f"3 {a} {b} {c}\n" for a, b, c in f)
    (out / "off" / "cow_patch.off").write_text(off)

    (out / "stl").mkdir(parents=True, exist_ok=True)
    small = f[:40]
    stl = "solid patch\n"
    for tri in small:
        stl += " facet normal 0 0 1\n  outer loop\n"
        stl += "".join("   vertex %.6g %.6g %.6g\n" % v[i] for i in tri)
        stl += "  endloop\n endfacet\n"
    (out / "stl" / "cow_patch_ascii.stl").write_text(stl + "endsolid patch\n")
    binary = b"skinbot fuzz seed".ljust(80, b" ") + struct.pack("<I", len(small))
    for tri in small:
        binary += struct.pack("<3f", 0, 0, 1)
        for i in tri:
            binary += struct.pack("<3f", *v[i])
        binary += b"\0\0"
    (out / "stl" / "cow_patch_binary.stl").write_bytes(binary)

    (out / "ply").mkdir(parents=True, exist_ok=True)
    def header(fmt):
        return (f"ply\nformat {fmt} 1.0\ncomment skinbot seed\nelement vertex {len(v)}\n"
                "property float x\nproperty float y\nproperty float z\n"
                f"element face {len(f)}\nproperty list uchar int vertex_indices\nend_header\n")
    ply = header("ascii") + "".join(f"{x:.6g} {y:.6g} {z:.6g}\n" for x, y, z in v)
    ply += "".join(f"3 {a} {b} {c}\n" for a, b, c in f)
    (out / "ply" / "cow_patch_ascii.ply").write_text(ply)
    for fmt, e in (("binary_little_endian", "<"), ("binary_big_endian", ">")):
        data = header(fmt).encode()
        data += b"".join(struct.pack(e + "3f", *p) for p in v)
        data += b"".join(struct.pack(e + "B3i", 3, *tri) for tri in f)
        (out / "ply" / f"cow_patch_{fmt}.ply").write_bytes(data)


def main():
    out = pathlib.Path(sys.argv[1])
    v, f = mesh_patch(ROOT / "robots" / "cow" / "cow.obj")
    write_meshes(out, v, f)
    for body in sorted(ROOT.glob("robots/*/body.obj")):
        cut = body.read_bytes()[:16384]
        cut = cut[: cut.rfind(b"\n") + 1]
        (out / "obj" / f"{body.parent.name}_head.obj").write_bytes(cut)

    def copy(target, files):
        (out / target).mkdir(parents=True, exist_ok=True)
        for p in files:
            rel = p.relative_to(ROOT).as_posix().replace("/", "_")
            shutil.copyfile(p, out / target / rel)

    copy("robot", sorted(ROOT.glob("robots/**/*.toml")) + sorted(ROOT.glob("examples/**/robot.toml")))
    copy("scenario", [p for p in sorted(ROOT.glob("examples/**/*.toml")) if p.name != "robot.toml"])
    copy("targets_csv", sorted(ROOT.glob("examples/**/*.csv")))
    (out / "targets_csv" / "small.csv").write_text(
        "time_s,front_left_hip,front_left_knee,tail_1\n0,0,0,0\n0.5,0.1,-0.2,0.3\n1,0,0,0\n")
    copy("png", [p for p in sorted(ROOT.glob("tests/golden/**/*.png")) if p.stat().st_size < 100_000])


if __name__ == "__main__":
    main()
