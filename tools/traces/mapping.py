"""Source-joint -> project-joint mapping (the joints of docs/DESIGN.md §8).

A mapping gives, for each project joint J in JOINTS, a list of alternatives; an alternative is a
tuple of source joint names whose mean position becomes J (one name: that joint; two names: their
midpoint). The first alternative whose joints all exist in the source is used. Source names match
case-insensitively, and for BVH a namespace prefix ("mixamorig:Hips") is ignored.

Command-line override (every importer): --map J=NAME or --map J=NAME1+NAME2, repeatable.
The tables are in tools/traces/README.md and in each importer's --help.
"""

import numpy as np

from .trace_io import JOINTS

# Kinect v2 SDK JointType names (25 joints, camera space in metres).
KINECT2_JOINTS = (
    "SpineBase", "SpineMid", "Neck", "Head", "ShoulderLeft", "ElbowLeft", "WristLeft", "HandLeft",
    "ShoulderRight", "ElbowRight", "WristRight", "HandRight", "HipLeft", "KneeLeft", "AnkleLeft",
    "FootLeft", "HipRight", "KneeRight", "AnkleRight", "FootRight", "SpineShoulder", "HandTipLeft",
    "ThumbLeft", "HandTipRight", "ThumbRight")

KINECT2_MAP = {
    "HC": [("SpineBase",)],
    "SC": [("SpineShoulder",)],
    "HEAD": [("Head",)],
    "LS": [("ShoulderLeft",)], "LE": [("ElbowLeft",)], "LW": [("WristLeft",)],
    "RS": [("ShoulderRight",)], "RE": [("ElbowRight",)], "RW": [("WristRight",)],
    "ABD": [("SpineMid",)],
    # Kinect v2 has no chest joint: the chest is midway between SpineMid and SpineShoulder.
    "SPINE": [("SpineMid", "SpineShoulder")],
}

# Azure Kinect Body Tracking K4ABT_JOINT_* in k4abt_joint_id_t order (32 joints, millimetres).
K4ABT_JOINTS = (
    "PELVIS", "SPINE_NAVEL", "SPINE_CHEST", "NECK", "CLAVICLE_LEFT", "SHOULDER_LEFT", "ELBOW_LEFT",
    "WRIST_LEFT", "HAND_LEFT", "HANDTIP_LEFT", "THUMB_LEFT", "CLAVICLE_RIGHT", "SHOULDER_RIGHT",
    "ELBOW_RIGHT", "WRIST_RIGHT", "HAND_RIGHT", "HANDTIP_RIGHT", "THUMB_RIGHT", "HIP_LEFT",
    "KNEE_LEFT", "ANKLE_LEFT", "FOOT_LEFT", "HIP_RIGHT", "KNEE_RIGHT", "ANKLE_RIGHT", "FOOT_RIGHT",
    "HEAD", "NOSE", "EYE_LEFT", "EAR_LEFT", "EYE_RIGHT", "EAR_RIGHT")

K4ABT_MAP = {
    "HC": [("PELVIS",)],
    # k4abt NECK sits at the base of the neck between the clavicles, like Kinect v2 SpineShoulder.
    "SC": [("NECK",)],
    "HEAD": [("HEAD",)],
    "LS": [("SHOULDER_LEFT",)], "LE": [("ELBOW_LEFT",)], "LW": [("WRIST_LEFT",)],
    "RS": [("SHOULDER_RIGHT",)], "RE": [("ELBOW_RIGHT",)], "RW": [("WRIST_RIGHT",)],
    "ABD": [("SPINE_NAVEL",)],
    "SPINE": [("SPINE_CHEST",)],
}

# BVH: names differ between skeletons; alternatives cover the CMU, Mixamo and the older
# Hips/Chest/LeftCollar/LeftShoulder/LeftElbow/LeftWrist conventions. LeftArm (CMU, Mixamo) is the
# shoulder joint there; where it is missing, LeftShoulder is (in CMU LeftShoulder is the clavicle,
# hence LeftArm is tried first).
BVH_MAP = {
    "HC": [("Hips",), ("Hip",), ("Pelvis",), ("Root",)],
    "SC": [("Neck",), ("Neck1",), ("LowerNeck",)],
    "HEAD": [("Head",)],
    "LS": [("LeftArm",), ("LeftUpArm",), ("LeftShoulder",)],
    "LE": [("LeftForeArm",), ("LeftLowArm",), ("LeftElbow",)],
    "LW": [("LeftHand",), ("LeftWrist",)],
    "RS": [("RightArm",), ("RightUpArm",), ("RightShoulder",)],
    "RE": [("RightForeArm",), ("RightLowArm",), ("RightElbow",)],
    "RW": [("RightHand",), ("RightWrist",)],
    "ABD": [("Spine",), ("Abdomen",), ("LowerBack",), ("Chest",)],
    "SPINE": [("Spine2",), ("Spine1",), ("Chest2",), ("Chest",), ("UpperChest",)],
}


def normalise(name, strip_namespace=False):
    if strip_namespace and ":" in name:
        name = name.rsplit(":", 1)[1]
    return name.strip().lower()


def parse_overrides(items, table):
    """--map J=NAME[+NAME2] items -> a copy of table with those joints replaced."""
    out = {j: list(alts) for j, alts in table.items()}
    for item in items or []:
        if "=" not in item:
            raise ValueError(f"--map {item!r}: expected J=NAME or J=NAME1+NAME2")
        j, rhs = item.split("=", 1)
        j = j.strip().upper()
        if j not in JOINTS:
            raise ValueError(f"--map {item!r}: {j!r} is not a trace joint ({' '.join(JOINTS)})")
        names = tuple(n.strip() for n in rhs.split("+"))
        if not names or any(n == "" for n in names):
            raise ValueError(f"--map {item!r}: empty source joint name")
        out[j] = [names]
    return out


def resolve(table, source_names, strip_namespace=False):
    """Pick, per project joint, the source joint indices to average.

    source_names: the source's joint names in index order. Returns {J: [index, ...]}.
    Raises ValueError naming the joint and the alternatives tried when one cannot be resolved."""
    index = {}
    for i, n in enumerate(source_names):
        index.setdefault(normalise(n, strip_namespace), i)
    out = {}
    for j in JOINTS:
        alts = table[j]
        for alt in alts:
            keys = [normalise(n, strip_namespace) for n in alt]
            if all(k in index for k in keys):
                out[j] = [index[k] for k in keys]
                break
        else:
            tried = ", ".join("+".join(a) for a in alts)
            raise ValueError(f"no source joint for {j} (tried {tried}): give --map {j}=NAME")
    return out


def apply(resolved, source_pos):
    """source_pos (N, M, 3) -> (N, 11, 3) in JOINTS order (mean of each joint's sources)."""
    src = np.asarray(source_pos, dtype=float)
    out = np.empty((src.shape[0], len(JOINTS), 3))
    for k, j in enumerate(JOINTS):
        out[:, k, :] = np.mean(src[:, resolved[j], :], axis=1)
    return out


def table_text(table):
    """The mapping as text lines for --help."""
    lines = ["joint mapping (trace joint <- source joint; A+B = midpoint; alternatives by '|'):"]
    for j in JOINTS:
        lines.append(f"  {j:<6} <- " + " | ".join("+".join(a) for a in table[j]))
    return "\n".join(lines)
