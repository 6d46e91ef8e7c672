#!/usr/bin/python3
"""Writes the MuJoCo scene of the closed-loop benchmark from the kinsweep model file.

    /usr/bin/python3 bench/closed_loop/make_mjcf.py bench/closed_loop/panda_scene.yaml \
        > bench/closed_loop/panda_scene.xml
    /usr/bin/python3 bench/closed_loop/make_mjcf.py bench/closed_loop/justin_scene.yaml \
        --density 100 > bench/closed_loop/justin_scene.xml

The robot is the model file's URDF: its bodies, joints (range, damping), inertials and
motors with the URDF's effort limits. Its collision geometry becomes MuJoCo geoms: every
URDF cylinder that comes with a sphere of its radius at each end is, with them, a capsule
(the union is the capsule exactly); the capsule's segment joins the two sphere centres and
its radius grows by the farthest distance of a cylinder end centre from that segment, so a
URDF whose rpy is rounded (1.57 for pi/2) still lies inside. Other shapes are kept as they
are. The model file's boxes become static geoms, its SRDF's disabled pairs contact
excludes. Prismatic joints (the fingers) are welded at 0, as the benchmark holds them.

A planar joint (a mobile base) becomes two slides (x, y) and a hinge (yaw) of its child,
named <joint>_x, <joint>_y, <joint>_yaw, each with an unlimited motor: the base is velocity
controlled, the benchmark's drive decides its accelerations. A root link named "world" is
MuJoCo's world body. Links without an inertial get one from their geoms (--density, kg/m^3,
for all geoms; MuJoCo's default is water). Where the model file keeps kinsweep's default
pairs.skip_adjacent, links joined by one moving joint are excluded too (the SRDF's pairs
already hold the Panda's), and so are the link pairs of its pairs.disable.
"""
import argparse
import math
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np
import yaml


def rpy_matrix(rpy):
    r, p, y = rpy
    rx = np.array([[1, 0, 0], [0, math.cos(r), -math.sin(r)], [0, math.sin(r), math.cos(r)]])
    ry = np.array([[math.cos(p), 0, math.sin(p)], [0, 1, 0], [-math.sin(p), 0, math.cos(p)]])
    rz = np.array([[math.cos(y), -math.sin(y), 0], [math.sin(y), math.cos(y), 0], [0, 0, 1]])
    return rz @ ry @ rx


def quat(m):
    """(w, x, y, z) of a rotation matrix."""
    w = math.sqrt(max(0.0, 1 + m[0, 0] + m[1, 1] + m[2, 2])) / 2
    x = math.copysign(math.sqrt(max(0.0, 1 + m[0, 0] - m[1, 1] - m[2, 2])) / 2, m[2, 1] - m[1, 2])
    y = math.copysign(math.sqrt(max(0.0, 1 - m[0, 0] + m[1, 1] - m[2, 2])) / 2, m[0, 2] - m[2, 0])
    z = math.copysign(math.sqrt(max(0.0, 1 - m[0, 0] - m[1, 1] + m[2, 2])) / 2, m[1, 0] - m[0, 1])
    return (w, x, y, z)


def origin(el):
    o = el.find("origin") if el is not None else None
    xyz = [float(v) for v in (o.get("xyz", "0 0 0").split() if o is not None else "0 0 0".split())]
    rpy = [float(v) for v in (o.get("rpy", "0 0 0").split() if o is not None else "0 0 0".split())]
    return np.array(xyz), rpy_matrix(rpy)


def fmt(v):
    return " ".join(f"{x:.9g}" for x in v)


def point_segment(p, a, b):
    ab = b - a
    t = min(1.0, max(0.0, float(np.dot(p - a, ab) / np.dot(ab, ab))))
    return float(np.linalg.norm(p - (a + t * ab)))


def link_geoms(link):
    """MJCF geom lines of one link's collision elements, in the link frame."""
    shapes = []
    for c in link.findall("collision"):
        p, R = origin(c)
        g = c.find("geometry")[0]
        attrs = {k: [float(x) for x in v.split()] for k, v in g.attrib.items() if k != "filename"}
        shapes.append((g.tag, {k: v[0] if len(v) == 1 else v for k, v in attrs.items()}, p, R))
    used = [False] * len(shapes)
    out = []
    for i, (tag, a, p, R) in enumerate(shapes):
        if tag != "cylinder":
            continue
        axis = R[:, 2] * a["length"] / 2
        ends = [p - axis, p + axis]
        spheres = []
        for e in ends:
            best = None
            for j, (t2, a2, p2, _) in enumerate(shapes):
                if t2 == "sphere" and not used[j] and abs(a2["radius"] - a["radius"]) < 1e-9:
                    d = np.linalg.norm(p2 - e)
                    if d < 1e-3 and (best is None or d < best[0]):
                        best = (d, j)
            spheres.append(best)
        if None in spheres or spheres[0][1] == spheres[1][1]:
            continue
        used[i] = used[spheres[0][1]] = used[spheres[1][1]] = True
        a0, b0 = shapes[spheres[0][1]][2], shapes[spheres[1][1]][2]
        grow = max(point_segment(e, a0, b0) for e in ends)
        out.append(f'<geom type="capsule" fromto="{fmt(a0)} {fmt(b0)}" size="{a["radius"] + grow:.9g}"/>')
    for i, (tag, a, p, R) in enumerate(shapes):
        if used[i]:
            continue
        q = fmt(quat(R))
        if tag == "sphere":
            out.append(f'<geom type="sphere" pos="{fmt(p)}" size="{a["radius"]:.9g}"/>')
        elif tag == "cylinder":
            out.append(f'<geom type="cylinder" pos="{fmt(p)}" quat="{q}" size="{a["radius"]:.9g} {a["length"] / 2:.9g}"/>')
        elif tag == "box":
            s = np.array(a["size"]) / 2
            out.append(f'<geom type="box" pos="{fmt(p)}" quat="{q}" size="{fmt(s)}"/>')
        else:
            sys.exit(f"make_mjcf: {link.get('name')}: no MuJoCo form for <{tag}>")
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("model")
    ap.add_argument("--density", type=float, help="geom density [kg/m^3] for links without an inertial")
    args = ap.parse_args()
    model_path = args.model
    base = os.path.dirname(os.path.abspath(model_path))
    with open(model_path) as f:
        mf = yaml.safe_load(f)
    urdf = ET.parse(os.path.join(base, mf["urdf"])).getroot()
    srdf = ET.parse(os.path.join(base, mf["srdf"])).getroot() if "srdf" in mf else None
    links = {l.get("name"): l for l in urdf.findall("link")}
    joints = urdf.findall("joint")
    children = {}
    child_links = set()
    for j in joints:
        children.setdefault(j.find("parent").get("link"), []).append(j)
        child_links.add(j.find("child").get("link"))
    root = next(n for n in links if n not in child_links)
    world_root = root == "world"  # MuJoCo's world body: the root's children hang on it directly
    motors = []
    base_motors = []  # the MuJoCo joints of planar joints (slides and hinge)
    adjacent = []     # link pairs joined by one moving joint

    def body(name, indent, joint=None):
        link = links[name]
        pad = " " * indent
        lines = []
        if joint is None:
            head = f'{pad}<body name="{name}">'
        else:
            p, R = origin(joint)
            head = f'{pad}<body name="{name}" pos="{fmt(p)}" quat="{fmt(quat(R))}">'
        lines.append(head)
        inertial = link.find("inertial")
        # A massless link (panda_link8, the TCP) is welded to its parent: no inertial.
        if inertial is not None and float(inertial.find("mass").get("value")) > 0:
            p, R = origin(inertial)
            i = inertial.find("inertia").attrib
            mass = float(inertial.find("mass").get("value"))
            I = np.array([[float(i["ixx"]), float(i["ixy"]), float(i["ixz"])],
                          [float(i["ixy"]), float(i["iyy"]), float(i["iyz"])],
                          [float(i["ixz"]), float(i["iyz"]), float(i["izz"])]])
            I = R @ I @ R.T
            full = [I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2]]
            lines.append(f'{pad}  <inertial pos="{fmt(p)}" mass="{mass:.9g}" fullinertia="{fmt(full)}"/>')
        if joint is not None and joint.get("type") == "planar":
            ax = joint.find("axis")
            if ax is None or [float(v) for v in ax.get("xyz").split()] != [0.0, 0.0, 1.0]:
                sys.exit(f"make_mjcf: planar joint {joint.get('name')}: the plane normal must be +z")
            n = joint.get("name")
            lines.append(f'{pad}  <joint name="{n}_x" type="slide" axis="1 0 0"/>')
            lines.append(f'{pad}  <joint name="{n}_y" type="slide" axis="0 1 0"/>')
            lines.append(f'{pad}  <joint name="{n}_yaw" type="hinge" axis="0 0 1"/>')
            base_motors.extend([f"{n}_x", f"{n}_y", f"{n}_yaw"])
        if joint is not None and joint.get("type") in ("revolute", "continuous"):
            ax = joint.find("axis").get("xyz")
            lim = joint.find("limit")
            dyn = joint.find("dynamics")
            damping = float(dyn.get("damping", 0)) if dyn is not None else 0.0
            rng = f' range="{lim.get("lower")} {lim.get("upper")}" limited="true"' if joint.get("type") == "revolute" else ""
            lines.append(f'{pad}  <joint name="{joint.get("name")}" type="hinge" axis="{ax}"{rng} damping="{damping:.9g}"/>')
            motors.append((joint.get("name"), float(lim.get("effort"))))
        for g in link_geoms(link):
            lines.append(f"{pad}  {g}")
        for cj in children.get(name, []):
            if cj.get("type") in ("revolute", "continuous", "planar", "prismatic") and not (world_root and name == root):
                adjacent.append((name, cj.find("child").get("link")))
            lines += body(cj.find("child").get("link"), indent + 2, cj)
        lines.append(f"{pad}</body>")
        return lines

    if world_root:
        if links[root].findall("collision"):
            sys.exit("make_mjcf: the world link has collision geometry")
        robot = []
        for cj in children.get(root, []):
            robot += body(cj.find("child").get("link"), 4, cj)
    else:
        robot = body(root, 4)
    needs_inertia = any(links[j.find("child").get("link")].find("inertial") is None
                        for j in joints if j.get("type") in ("revolute", "continuous", "planar"))
    out = [
        f"<!-- Written by bench/closed_loop/make_mjcf.py from {os.path.basename(model_path)}; do not edit. -->",
        f'<mujoco model="{mf.get("name", "scene")}">',
        '  <compiler angle="radian" inertiafromgeom="auto"/>' if needs_inertia else '  <compiler angle="radian"/>',
        # Contacts exert no force: the benchmark judges distances, it does not simulate
        # the impact. Every body pair the SRDF does not disable is a candidate.
        '  <option timestep="0.001" integrator="Euler"><flag contact="disable" filterparent="disable"/></option>',
        '  <size nconmax="4000" njmax="4000"/>',
    ]
    if args.density is not None:
        out.append(f'  <default><geom density="{args.density:g}"/></default>')
    out.append("  <worldbody>")
    # Frames the model file fixes to the root, for its bodies.
    fixed = {root: (np.zeros(3), np.eye(3))}
    for j in mf.get("joints", []):
        if j.get("type") == "fixed" and j.get("parent") == root:
            o = j.get("origin", {})
            fixed[j["child"]] = (np.array(o.get("xyz", [0, 0, 0]), dtype=float), rpy_matrix(o.get("rpy", [0, 0, 0])))
    for b in mf.get("bodies", []):
        if "box" not in b:
            sys.exit(f"make_mjcf: body {b['name']}: only boxes")
        if b["frame"] not in fixed:
            sys.exit(f"make_mjcf: body {b['name']}: only boxes on frames fixed to the root {root}")
        p_root_frame, R_root_frame = fixed[b["frame"]]
        o = b.get("origin", {})
        p = p_root_frame + R_root_frame @ np.array(o.get("xyz", [0, 0, 0]), dtype=float)
        R = R_root_frame @ rpy_matrix(o.get("rpy", [0, 0, 0]))
        out.append(f'    <geom name="{b["name"]}" type="box" pos="{fmt(p)}" quat="{fmt(quat(R))}" size="{fmt(np.array(b["box"]) / 2)}"/>')
    out += robot
    out.append("  </worldbody>")
    excluded = []
    if srdf is not None:
        for d in srdf.findall("disable_collisions"):
            l1, l2 = d.get("link1"), d.get("link2")
            if l1 in links and l2 in links:
                excluded.append((l1, l2))
    if (mf.get("pairs") or {}).get("skip_adjacent", True):
        excluded += [p for p in adjacent if p not in excluded and p[::-1] not in excluded]
    # pairs.disable naming two links of the URDF: their bodies are never checked.
    for l1, l2 in (mf.get("pairs") or {}).get("disable", []):
        if l1 not in links or l2 not in links:
            sys.exit(f"make_mjcf: pairs.disable [{l1}, {l2}]: only pairs of URDF links")
        if (l1, l2) not in excluded and (l2, l1) not in excluded:
            excluded.append((l1, l2))
    if srdf is not None or excluded:
        out.append("  <contact>")
        for l1, l2 in excluded:
            out.append(f'    <exclude body1="{l1}" body2="{l2}"/>')
        out.append("  </contact>")
    out.append("  <actuator>")
    for name in base_motors:
        out.append(f'    <motor name="{name}" joint="{name}" ctrllimited="false"/>')
    for name, effort in motors:
        out.append(f'    <motor name="{name}" joint="{name}" ctrllimited="true" ctrlrange="{-effort:g} {effort:g}"/>')
    out.append("  </actuator>")
    out.append("</mujoco>")
    print("\n".join(out))


if __name__ == "__main__":
    main()
