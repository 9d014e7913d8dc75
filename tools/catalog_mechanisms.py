"""The generated catalog: one :class:`~catalog_tally.Mechanism` record a file, each with its
geometry (from the parameters that define it), its citation and the reason its count and mobility
differ; :data:`CATALOG` lists them in order. Edit here and run ``python tools/make_catalog.py``.
"""
from __future__ import annotations

import sympy as sp

from catalog_exact import (DEG120, DEG240, MINUS90, PLUS90, Q, SQRT3, ZERO, add, axis_of, cross, dh,
                           dh_frames, ht, neg, p2, p3, rot_x, vec)
from catalog_tally import F, P, R, S, U, contact, mechanism

# ---------------------------------------------------------------------------------------------
# the lecture notes' examples
# ---------------------------------------------------------------------------------------------

NOTES = "Lecture notes on grasping (shared/seed/grasping-notes.md)"
MR = "K. M. Lynch and F. C. Park, Modern Robotics (Cambridge University Press, 2017)"
HANDBOOK = ("D. Prattichizzo and J. C. Trinkle, \"Grasping\", Springer Handbook of Robotics, "
            "ch. 28 (2008; ch. 38 of the 2nd ed., 2016)")

BODY_ON_REVOLUTE_PLANAR = mechanism(
    "body_on_revolute_planar.yaml", name="Body on a revolute joint (planar)", space="planar",
    cite="notes p. 1; Lynch & Park 2.2",
    why="Agree: no loop, so no equation can repeat another.",
    description="A single body pinned to ground by a revolute joint in the plane: the pin fixes "
                "one point of the body (2 equations), leaving the rotation about it, 3 - 2 = 1.",
    source=f"{NOTES}, p. 1 (planar case: 3 dof - 2 constraint equations = 1 dof); {MR}, sec. 2.2.",
    bodies=["ground", "body"],
    joints=[R("pin", "ground", "body", p2(1, 0))],
    mobility=1, count=1)

BODY_ON_REVOLUTE_SPATIAL = mechanism(
    "body_on_revolute_spatial.yaml", name="Body on a revolute joint (spatial)",
    cite="notes p. 1; Lynch & Park 2.2",
    why="Agree: no loop, so no equation can repeat another.",
    description="A single body on a hinge in space: a point on the axis is fixed (3 equations) and "
                "the axis direction is fixed (2 independent equations, the third component follows "
                "from the unit length), so 6 - 5 = 1.",
    source=f"{NOTES}, p. 1 (spatial case: point on joint axis fixed, two more equations for the "
           f"axis direction); {MR}, sec. 2.2.",
    bodies=["ground", "body"],
    joints=[R("hinge", "ground", "body", p3(1, 0, 0), p3(0, 0, 1))],
    mobility=1, count=1)

# a Grashof crank-rocker: ground AD = 4, crank AB = 1, rocker DC = 3, coupler BC = 8 sqrt(2)/5
FB_A, FB_B, FB_C, FB_D = (0, 0), (Q(3, 5), Q(4, 5)), (Q(11, 5), Q(12, 5)), (4, 0)
FOUR_BAR_PARAMS = ["ground A = (0, 0), D = (4, 0); crank AB = 1 at cos 3/5, sin 4/5;",
                   "rocker DC = 3 at cos -3/5, sin 4/5; coupler BC = 8*sqrt(2)/5 (Grashof crank-rocker)"]

FOUR_BAR_PLANAR = mechanism(
    "four_bar_planar.yaml", name="Planar four-bar linkage", space="planar",
    cite="notes p. 2; Lynch & Park 2.2.1",
    why="Agree: the four pins of a planar loop in general position are independent.",
    description="A Grashof crank-rocker four-bar in a general pose: 3 moving links (9 freedoms) and "
                "4 pins (8 equations) leave 1, and no equation repeats another.",
    source=f"{NOTES}, p. 2 (12 dof - 11 constraints = 1, \"not an equality because sometimes "
           f"constraints are dependent\"); {MR}, sec. 2.2.1 (four-bar: 1 dof).",
    bodies=["ground", "crank", "coupler", "rocker"],
    joints=[R("A", "ground", "crank", p2(*FB_A)), R("B", "crank", "coupler", p2(*FB_B)),
            R("C", "coupler", "rocker", p2(*FB_C)), R("D", "rocker", "ground", p2(*FB_D))],
    mobility=1, count=1, params=FOUR_BAR_PARAMS)

FOUR_BAR_SPATIAL_PARALLEL = mechanism(
    "four_bar_spatial_parallel.yaml", name="Four-bar linkage with parallel axes, counted in space",
    cite="notes p. 2",
    why=("All axes parallel: the force along z and the moments about x and y are carried round the"
         " loop, 3 equations repeat, mobility 1 against the count -2."),
    description="The planar four-bar modelled with spatial revolute joints whose axes are all "
                "parallel: Kutzbach gives 18 - 20 = -2, but the loop really moves with 1 dof, so 3 of "
                "the 20 equations are dependent (the moments about x and y and the force along z that "
                "parallel hinges carry among themselves).",
    source=f"{NOTES}, p. 2 (24 - 6 - 4*5 = -2, \"Really there is 1 dof\": 3 of the 20 constraint "
           f"equations are dependent); {MR}, sec. 2.2.1.",
    bodies=["ground", "crank", "coupler", "rocker"],
    joints=[R("A", "ground", "crank", p3(*FB_A, 0), p3(0, 0, 1)),
            R("B", "crank", "coupler", p3(*FB_B, 0), p3(0, 0, 1)),
            R("C", "coupler", "rocker", p3(*FB_C, 0), p3(0, 0, 1)),
            R("D", "rocker", "ground", p3(*FB_D, 0), p3(0, 0, 1))],
    mobility=1, count=-2, params=FOUR_BAR_PARAMS)

# --- PUMA 560, standard DH (Corke & Armstrong-Helouvry 1994; Corke's Robotics Toolbox) ---------
PUMA_DH = [  # (d, a, alpha)
    (0, 0, PLUS90), (0, Q(4318, 10000), ZERO), (Q(15005, 100000), Q(203, 10000), MINUS90),
    (Q(4318, 10000), 0, PLUS90), (0, 0, MINUS90), (0, 0, ZERO)]
PUMA_T = [Q(1, 3), Q(-1, 4), Q(1, 2), Q(1, 3), Q(-1, 2), Q(1, 5)]  # tan(q_i/2), a general pose
PUMA_SOURCE = ("P. I. Corke and B. Armstrong-Helouvry, \"A search for consensus among model "
               "parameters reported for the PUMA 560 robot\", Proc. IEEE ICRA 1994, 1608-1613 "
               "(standard DH: a2 = 0.4318, a3 = 0.0203, d3 = 0.15005, d4 = 0.4318)")


def arm_held(dh_table, tangents):
    rows = [(ht(t), d, a, al) for t, (d, a, al) in zip(tangents, dh_table)]
    frames = dh_frames(rows)
    n = len(rows)
    links = [f"link{i}" for i in range(1, n + 1)]
    bodies = ["ground"] + links
    joints = []
    for i in range(n):
        point, axis = axis_of(frames[i])
        joints.append(R(f"J{i + 1}", bodies[i], bodies[i + 1], point, axis))
    joints.append(F("held", links[-1], "ground"))
    return bodies, joints


def dh_params(dh_table, tangents):
    lines = []
    for i, ((d, a, al), t) in enumerate(zip(dh_table, tangents), start=1):
        deg = {PLUS90: "90", MINUS90: "-90", ZERO: "0"}[al]
        q = "0" if t == 0 else f"2*atan({t})"
        lines.append(f"J{i}: d = {float(d):g}, a = {float(a):g}, alpha = {deg} deg, q = {q}")
    return lines


bodies, joints = arm_held(PUMA_DH, PUMA_T)
PUMA560_HELD = mechanism(
    "puma560_held.yaml", name="6R arm (PUMA 560) held at its end effector, general pose",
    cite="notes p. 3; Corke & Armstrong-Helouvry 1994",
    why="Agree at a general pose: the six hinge screws are independent, IK solutions isolated.",
    description="The standard IK situation: the PUMA 560's last link is fixed to ground. 6 moving "
                "links (36 freedoms) against 6 hinges and the hold (36 equations) leave 0, and away "
                "from singularities the constraints are independent: the IK solutions are isolated.",
    source=f"{NOTES}, p. 3 (\"fix the end effector ... = 0 dof. IK solns are isolated\"); "
           f"{PUMA_SOURCE}.",
    bodies=bodies, joints=joints, mobility=0, count=0,
    params=["standard DH, joint i's axis is z_(i-1) of the DH frames at the given angles:"]
    + dh_params(PUMA_DH, PUMA_T))

PUMA_T_SING = PUMA_T[:4] + [0] + PUMA_T[5:]
bodies, joints = arm_held(PUMA_DH, PUMA_T_SING)
PUMA560_HELD_WRIST_SINGULAR = mechanism(
    "puma560_held_wrist_singular.yaml",
    cite="notes p. 3; Spong et al. ch. 4",
    why="q5 = 0 makes axes 4 and 6 collinear: their screws repeat, 1 dependent, mobility 1.",
    name="6R arm (PUMA 560) held at its end effector, wrist singularity",
    description="The same held PUMA 560 with q5 = 0: the axes of joints 4 and 6 are collinear, so "
                "turning joint 4 against joint 6 moves links 4 and 5 without moving the held end "
                "effector; the count is still 0 but the rank drops by one, mobility 1 "
                "(instantaneous).",
    source=f"{NOTES}, p. 3; M. W. Spong, S. Hutchinson and M. Vidyasagar, Robot Modeling and "
           f"Control (Wiley, 2006), ch. 4, wrist singularities (theta5 = 0 aligns z3 and z5); "
           f"{PUMA_SOURCE}.",
    bodies=bodies, joints=joints, mobility=1, count=0,
    params=["standard DH at the wrist singularity q5 = 0:"] + dh_params(PUMA_DH, PUMA_T_SING))

# --- Barrett WAM, standard DH (shared/notes/FIELD.md; Barrett WAM user's guide) ---------------
WAM_DH = [(0, 0, MINUS90), (0, 0, PLUS90), (Q(55, 100), Q(45, 1000), MINUS90),
          (0, Q(-45, 1000), PLUS90), (Q(3, 10), 0, MINUS90), (0, 0, PLUS90), (Q(6, 100), 0, ZERO)]
WAM_T = [Q(1, 3), Q(1, 2), Q(-1, 3), Q(2), Q(1, 4), Q(-1, 2), Q(1, 5)]
bodies, joints = arm_held(WAM_DH, WAM_T)
WAM_HELD = mechanism(
    "wam_held.yaml", name="Barrett WAM (7R) held at its end effector",
    cite="notes p. 3; WAM DH (FIELD.md)",
    why="Agree: 7 hinges against the 6 equations of the hold leave the self-motion.",
    description="The 7-joint WAM with its last link fixed to ground: 7 moving links (42 freedoms) "
                "against 7 hinges and the hold (41 equations) leave 1, the self-motion of a redundant "
                "arm (the elbow swings about the shoulder-wrist line) that the IK problem leaves free.",
    source=f"{NOTES}, p. 3 (\"Consider WAM IK: 48 - 6 - 35 - 6 = 1 dof\"); Barrett WAM standard DH "
           f"as in shared/notes/FIELD.md (a3 = 0.045, a4 = -0.045, d3 = 0.55, d5 = 0.3, d7 = 0.06).",
    bodies=bodies, joints=joints, mobility=1, count=1,
    params=["standard DH, general pose:"] + dh_params(WAM_DH, WAM_T))

# --- grasps ------------------------------------------------------------------------------------
GRASP_PLANAR_THREE_CONTACTS_LOCKED = mechanism(
    "grasp_planar_three_contacts_locked.yaml",
    cite="notes p. 4; Prattichizzo & Trinkle",
    why="Agree: the three contact normals are not concurrent, so the contacts are independent.",
    name="Planar grasp: three frictionless contacts, finger fixed", space="planar",
    description="A square object touched by the palm (ground) at two points and by one finger, "
                "whose revolute joint is locked: finger 3 + object 3 freedoms against the locked pin "
                "(3) and three contacts (3) leave 0, and the contact normals (lines x = 1, y = 1/2, "
                "y = 3/2) are not concurrent, so the three contact equations are independent and "
                "the object is immobile to first order while the contacts are kept (unilaterally, "
                "three frictionless contacts cannot form-close a planar body; four are needed).",
    source=f"{NOTES}, p. 4 (finger 1 + object 3 dof; fix finger 1 + 3 contacts = 0 dof, "
           f"\"secure\"); {HANDBOOK}, contact models and first-order form closure; X. Markenscoff, "
           f"L. Ni and C. H. Papadimitriou, \"The geometry of grasping\", IJRR 9(1), 1990 (4 "
           f"frictionless contacts for planar form closure).",
    bodies=["ground", "finger", {"name": "object", "origin": p2(1, 1)}],
    joints=[R("knuckle", "ground", "finger", p2(3, 0), locked=True)],
    contacts=[contact("c1", "frictionless", "ground", "object", p2(1, 0), p2(0, 1)),
              contact("c2", "frictionless", "ground", "object", p2(0, Q(1, 2)), p2(1, 0)),
              contact("c3", "frictionless", "finger", "object", p2(2, Q(3, 2)), p2(-1, 0))],
    obj="object", mobility=0, count=0,
    params=["object: the square [0, 2] x [0, 2], centre (1, 1);",
            "c1 floor (1, 0) n = +y, c2 wall (0, 1/2) n = +x, c3 fingertip (2, 3/2) n = -x"])

GRASP_SPATIAL_TWO_CONTACTS_LOCKED = mechanism(
    "grasp_spatial_two_contacts_locked.yaml",
    cite="notes p. 4; Prattichizzo & Trinkle",
    why=("The two contacts' forces along the line joining them are one wrench (1 dependent): the "
         "object can spin about that line, mobility 1 against the count 0."),
    name="Spatial grasp: two hard-finger contacts, fingers locked",
    description="A ball held by two locked fingers (so the fingertips are part of the ground, as "
                "in the notes) through two hard-finger contacts: the count is 6 - 3 - 3 = 0, yet "
                "the ball can still spin about the line through the two contact points, since "
                "both contacts' forces along that line are one and the same wrench: rank 5, "
                "1 dependent, mobility 1. The spin is the object's own motion (its one neighbour "
                "is the ground), so it is not counted idle.",
    source=f"{NOTES}, p. 4 (fingers locked: 6 dof, 3 + 3 contact constraints \"= 1 dof (not "
           f"zero)\": the arithmetic is really count 0, rank 5, the 1 being the spin about the "
           f"contact line); {HANDBOOK}, hard-finger model.",
    bodies=["ground", {"name": "object", "origin": p3(0, 0, 0)}],
    contacts=[contact("c1", "hard_finger", "ground", "object", p3(Q(-1, 2), 0, 0), p3(1, 0, 0),
                      Q(1, 2)),
              contact("c2", "hard_finger", "ground", "object", p3(Q(3, 10), Q(2, 5), 0),
                      p3(Q(-3, 5), Q(-4, 5), 0), Q(1, 2))],
    obj="object", mobility=1, idle=0, count=0,
    params=["object: a ball of radius 1/2 at the origin; the locked fingertips touch it at",
            "(-1/2, 0, 0) and (3/10, 2/5, 0), normals pointing to its centre"])

# ---------------------------------------------------------------------------------------------
# planar classics
# ---------------------------------------------------------------------------------------------

SLIDER_CRANK = mechanism(
    "slider_crank.yaml", name="Slider-crank", space="planar",
    cite="Lynch & Park 2.2.1",
    why="Agree: one loop in general position, away from the dead centres.",
    description="Crank, connecting rod and slider on a straight guide, away from the dead centres: "
                "3 moving links (9 freedoms) against 3 pins and a slide (8 equations) leave 1, "
                "with no dependent equation.",
    source=f"{MR}, sec. 2.2.1 (slider-crank: N = 4, J = 4, 1 dof); R. L. Norton, Design of "
           f"Machinery, ch. 2.",
    bodies=["ground", "crank", "rod", "slider"],
    joints=[R("O", "ground", "crank", p2(0, 0)), R("A", "crank", "rod", p2(Q(3, 5), Q(4, 5))),
            R("B", "rod", "slider", p2(Q(21, 10), 0)),
            P("guide", "slider", "ground", p2(1, 0), p2(Q(21, 10), 0))],
    mobility=1, count=1,
    params=["crank 1 at cos 3/5, sin 4/5; rod 1.7 (horizontal run 1.5); zero offset"])

WATT_SIX_BAR = mechanism(
    "watt_six_bar.yaml", name="Watt six-bar linkage", space="planar",
    cite="Lynch & Park 2.2.1; Tsai 2001",
    why="Agree: two independent loops in general position.",
    description="Watt's chain (the two ternary links joined directly), here with a ternary link as "
                "the frame: two four-bar loops in series, 5 moving links (15 freedoms) and 7 pins "
                "(14 equations) leave 1 in general position.",
    source=f"{MR}, sec. 2.2.1 (Watt six-bar: N = 6, J = 7, 1 dof); L.-W. Tsai, Mechanism Design: "
           f"Enumeration of Kinematic Structures According to Function (CRC, 2001), ch. on "
           f"six-bar chains.",
    bodies=["ground", "ternary", "link1", "link2", "link3", "link4"],
    joints=[R("O", "ground", "ternary", p2(0, 0)),
            R("A1", "ground", "link1", p2(4, 0)), R("A2", "ground", "link2", p2(-3, 1)),
            R("B1", "ternary", "link3", p2(1, 2)), R("B2", "ternary", "link4", p2(-1, 2)),
            R("C1", "link3", "link1", p2(4, 3)), R("C2", "link4", "link2", p2(-3, 3))],
    mobility=1, count=1,
    params=["ground (ternary) pivots O, A1, A2; moving ternary O-B1-B2; binaries A1-C1, B1-C1, "
            "A2-C2, B2-C2"])

STEPHENSON_SIX_BAR = mechanism(
    "stephenson_six_bar.yaml", name="Stephenson six-bar linkage", space="planar",
    cite="Lynch & Park 2.2.1; Tsai 2001",
    why="Agree: two independent loops in general position.",
    description="Stephenson's chain (the two ternary links not joined directly), here with a "
                "ternary link as the frame: a four-bar loop and a five-bar loop, 5 moving links (15 "
                "freedoms) and 7 pins (14 equations) leave 1 in general position.",
    source=f"{MR}, sec. 2.2.1 (Stephenson six-bar: N = 6, J = 7, 1 dof); L.-W. Tsai, Mechanism "
           f"Design: Enumeration of Kinematic Structures According to Function (CRC, 2001).",
    bodies=["ground", "ternary", "link1", "link2", "link3", "link4"],
    joints=[R("G1", "ground", "link1", p2(0, 0)), R("H1", "link1", "ternary", p2(1, 3)),
            R("G2", "ground", "link2", p2(4, 0)), R("H2", "link2", "ternary", p2(4, 4)),
            R("G3", "ground", "link3", p2(8, 1)), R("K", "link3", "link4", p2(9, 4)),
            R("H3", "link4", "ternary", p2(6, 3))],
    mobility=1, count=1,
    params=["ground (ternary) pivots G1, G2, G3; moving ternary H1-H2-H3; paths G1-H1, G2-H2, "
            "G3-K-H3"])

DOUBLE_PARALLELOGRAM = mechanism(
    "double_parallelogram.yaml", name="Double parallelogram (parallelogram with a redundant link)",
    cite="Lynch & Park 2.2.1",
    why=("The third crank, parallel and equal to the others, repeats their constraint: mobility 1 "
         "against the count 0."),
    space="planar",
    description="Three equal, parallel cranks between the ground and one coupler: Grubler gives "
                "12 - 12 = 0, but the equal parallel cranks keep the coupler translating on a circle, "
                "1 dof; the third crank repeats what the first two impose, 1 dependent equation "
                "(exact: the cranks are the same rational vector).",
    source=f"{MR}, sec. 2.2.1 (the parallelogram linkage with an added link: Grubler's formula "
           f"gives 0, the mechanism has 1 dof when the links are parallel and of equal length).",
    bodies=["ground", "crank1", "crank2", "crank3", "coupler"],
    joints=[R("A1", "ground", "crank1", p2(0, 0)), R("B1", "crank1", "coupler", p2(Q(6, 5), Q(8, 5))),
            R("A2", "ground", "crank2", p2(2, 0)), R("B2", "crank2", "coupler", p2(Q(16, 5), Q(8, 5))),
            R("A3", "ground", "crank3", p2(5, 0)), R("B3", "crank3", "coupler", p2(Q(31, 5), Q(8, 5)))],
    mobility=1, count=0,
    params=["ground pivots x = 0, 2, 5; every crank the vector (6/5, 8/5) (length 2)"])

FOUR_BAR_CHANGE_POINT = mechanism(
    "four_bar_change_point.yaml", name="Planar four-bar at its change point", space="planar",
    cite="Norton ch. 2; Mueller 2016",
    why=("All pivots collinear: the pin forces along the line balance (1 dependent), instantaneous"
         " mobility 2, finite 1."),
    description="A Grashof-equality four-bar (ground 5, crank 2, coupler 4, rocker 3: 2 + 5 = 4 + 3) "
                "in the pose where all four pivots are collinear: the pin forces along that line "
                "balance each other, 1 dependent equation, so the instantaneous mobility is 2 although "
                "the finite mobility is 1 (two motion branches cross here).",
    source="R. L. Norton, Design of Machinery (McGraw-Hill), ch. 2, the Grashof condition (the "
           "special-case Grashof linkage S + L = P + Q and its change points); A. Mueller, \"Local kinematic "
           "analysis of closed-loop linkages: mobility, singularities, and shakiness\", J. "
           "Mechanisms Robotics 8(4), 041013, 2016 (instantaneous vs finite mobility).",
    bodies=["ground", "crank", "coupler", "rocker"],
    joints=[R("A", "ground", "crank", p2(0, 0)), R("B", "crank", "coupler", p2(-2, 0)),
            R("C", "coupler", "rocker", p2(2, 0)), R("D", "rocker", "ground", p2(5, 0))],
    mobility=2, count=1, second_order=1, finite=1, branches=2,
    params=["A = (0, 0), B = (-2, 0), C = (2, 0), D = (5, 0): all pivots on the x axis"])

PARALLELOGRAM_FLAT = mechanism(
    "parallelogram_flat.yaml", name="Parallelogram four-bar in its flat pose", space="planar",
    cite="FIELD.md; Mueller 2016; Wampler et al. 2011",
    why="Folded flat, all pivots collinear: 1 dependent, instantaneous mobility 2, finite 1.",
    description="A parallelogram four-bar (ground 4, cranks 2, coupler 4) folded flat, all pivots on "
                "one line: the parallelogram and anti-parallelogram branches meet here, the rank "
                "drops by one and the instantaneous mobility is 2, the finite mobility 1.",
    source="shared/notes/FIELD.md (parallelogram four-bar in its flat pose: instantaneous 2, "
           "finite 1); A. Mueller, J. Mechanisms Robotics 8(4), 041013, 2016; C. W. Wampler, J. D. "
           "Hauenstein and A. J. Sommese, \"Mechanism mobility and a local dimension test\", Mech. "
           "Mach. Theory 46(9), 2011.",
    bodies=["ground", "crank", "coupler", "rocker"],
    joints=[R("A", "ground", "crank", p2(0, 0)), R("B", "crank", "coupler", p2(2, 0)),
            R("C", "coupler", "rocker", p2(6, 0)), R("D", "rocker", "ground", p2(4, 0))],
    mobility=2, count=1, second_order=1, finite=1, branches=2,
    params=["A = (0, 0), B = (2, 0), C = (6, 0), D = (4, 0)"])

PLANAR_5R = mechanism(
    "planar_5r.yaml", name="Planar five-bar (5R) linkage", space="planar",
    cite="Lynch & Park 2.2.1",
    why="Agree: one planar loop of five pins in general position.",
    description="A closed planar chain of four moving links and five pins: 12 - 10 = 2, the two "
                "inputs of a five-bar (e.g. both ground pivots driven), independent in general "
                "position.",
    source=f"{MR}, sec. 2.2.1 (five-bar linkage: N = 5, J = 5, 2 dof).",
    bodies=["ground", "link1", "link2", "link3", "link4"],
    joints=[R("A", "ground", "link1", p2(0, 0)), R("B", "link1", "link2", p2(Q(-1, 2), 2)),
            R("C", "link2", "link3", p2(Q(3, 2), 3)), R("D", "link3", "link4", p2(Q(7, 2), 2)),
            R("E", "link4", "ground", p2(3, 0))],
    mobility=2, count=2)

PLANAR_2R_ARM = mechanism(
    "planar_2r_arm.yaml", name="Planar 2R arm, free", space="planar",
    cite="Lynch & Park 2.2.1",
    why="Agree: an open chain has no dependent equation.",
    description="An open serial chain of two links and two pins: each pin leaves one rotation, "
                "6 - 4 = 2, and an open chain has no dependent equation.",
    source=f"{MR}, sec. 2.2.1 (a k-link planar serial chain of revolute joints has k dof).",
    bodies=["ground", "link1", "link2"],
    joints=[R("shoulder", "ground", "link1", p2(0, 0)),
            R("elbow", "link1", "link2", p2(Q(3, 5), Q(4, 5)))],
    mobility=2, count=2)

# planar 3-RPR: legs R (ground) - P - R (platform)
RPR_BASE = [(0, 0), (4, 0), (1, 4)]
RPR_PLAT = [(Q(3, 2), 1), (Q(5, 2), 1), (2, 2)]
bodies, joints = ["ground"], []
for k, (b, p) in enumerate(zip(RPR_BASE, RPR_PLAT), start=1):
    b, p = p2(*b), p2(*p)
    cyl, pis = f"cylinder{k}", f"piston{k}"
    bodies += [cyl, pis]
    joints += [R(f"R{k}", "ground", cyl, b), P(f"P{k}", cyl, pis, p - b, (b + p) / 2),
               R(f"r{k}", pis, "platform", p)]
bodies.append("platform")
PLANAR_3RPR = mechanism(
    "planar_3rpr.yaml", name="Planar 3-RPR parallel manipulator", space="planar",
    cite="Merlet 2006; Gosselin & Angeles 1990",
    why="Agree: the leg lines are not concurrent, the pose is not singular.",
    description="A platform carried by three legs, each a pin on the ground, a slider and a pin on "
                "the platform: 7 moving bodies (21 freedoms), 9 joints (18 equations), 3 dof; the "
                "leg lines are not concurrent, so the pose is not singular.",
    source="J.-P. Merlet, Parallel Robots, 2nd ed. (Springer, 2006), planar 3-dof manipulators; "
           "C. Gosselin and J. Angeles, \"Singularity analysis of closed-loop kinematic chains\", "
           "IEEE Trans. Robotics Automation 6(3), 1990.",
    bodies=bodies, joints=joints, mobility=3, count=3,
    params=["base pivots (0, 0), (4, 0), (1, 4); platform pivots (3/2, 1), (5/2, 1), (2, 2)"])

# ---------------------------------------------------------------------------------------------
# spatial classics
# ---------------------------------------------------------------------------------------------

# Bennett: a/sin(alpha) = b/sin(beta); tan(alpha/2) = 1/2, tan(beta/2) = 1/3 -> sin 4/5, 3/5
BEN_ALPHA, BEN_BETA = ht(Q(1, 2)), ht(Q(1, 3))
BEN_A, BEN_B = Q(1), Q(3, 4)   # a/sin(alpha) = b/sin(beta) = 5/4
assert BEN_A / BEN_ALPHA[1] == BEN_B / BEN_BETA[1]


def bennett_k(talpha, tbeta):
    """tan(th1/2) tan(th2/2) for links (a, alpha), (b, beta), (a, alpha), (b, beta)."""
    return (tbeta + talpha) / (tbeta - talpha)


def bennett_rows(t1, a, alpha, b, beta, k):
    """DH rows of a Bennett loop: th3 = -th1, th4 = -th2, tan(th1/2) tan(th2/2) = k."""
    th1, th2 = ht(t1), ht(k / t1)
    return [(th1, 0, a, alpha), (th2, 0, b, beta), (neg(th1), 0, a, alpha), (neg(th2), 0, b, beta)]


BEN_K = bennett_k(Q(1, 2), Q(1, 3))  # = -5
BEN_T1 = Q(2)
ben_rows = bennett_rows(BEN_T1, BEN_A, BEN_ALPHA, BEN_B, BEN_BETA, BEN_K)
ben_frames = dh_frames(ben_rows)
assert ben_frames[4] == sp.eye(4), "Bennett loop does not close"
ben_axes = [axis_of(f) for f in ben_frames[:4]]
links = ["ground", "link1", "link2", "link3"]
BENNETT = mechanism(
    "bennett.yaml", name="Bennett linkage",
    cite="Bennett 1903, 1914; Baker 1979",
    why=("Bennett's conditions (opposite links equal, a/sin alpha = b/sin beta) make 3 equations "
         "dependent: mobility 1 against -2."),
    description="The only movable spatial 4R loop: opposite links equal (a, alpha and b, beta) with "
                "a/sin(alpha) = b/sin(beta) = 5/4, here exactly in rationals. Kutzbach gives 18 - 20 "
                "= -2, yet it moves with 1 dof, so 3 equations are dependent.",
    source="G. T. Bennett, \"A new mechanism\", Engineering 76, 777-778, 1903, and \"The skew "
           "isogram mechanism\", Proc. London Math. Soc. (2) 13, 151-173, 1914; J. E. Baker, \"The "
           "Bennett, Goldberg and Myard linkages - in perspective\", Mech. Mach. Theory 14, "
           "239-253, 1979.",
    bodies=links,
    joints=[R(f"J{i + 1}", links[i], links[(i + 1) % 4], *ben_axes[i]) for i in range(4)],
    mobility=1, count=-2,
    params=["DH loop (d = 0): links 1, 3: a = 1, tan(alpha/2) = 1/2 (sin 4/5, cos 3/5);",
            "links 2, 4: b = 3/4, tan(beta/2) = 1/3 (sin 3/5, cos 4/5); a/sin(alpha) = b/sin(beta)",
            "angles: tan(th1/2) = 2, tan(th2/2) = -5/2 (product (tb + ta)/(tb - ta) = -5),",
            "th3 = -th1, th4 = -th2; joint i's axis is z_(i-1); the DH product closes exactly"])

# Goldberg 5R: Bennett B1 (above) and Bennett B2 share the link L0 = B1's link 4 (J4 -> J1, b, beta);
# B2's links: L0 (b, beta), (a', alpha'), (b, beta), (a', alpha') with a'/sin(alpha') = b/sin(beta).
GB_ALPHA2 = ht(Q(1, 4))                      # sin 8/17, cos 15/17
GB_A2 = BEN_B / BEN_BETA[1] * GB_ALPHA2[1]   # 10/17
GB_K2 = bennett_k(Q(1, 3), Q(1, 4))          # odd links (b, beta), even (a', alpha'): = -7
GB_T1 = Q(7, 3)
b2_rows = bennett_rows(GB_T1, BEN_B, BEN_BETA, GB_A2, GB_ALPHA2, GB_K2)
# B2's frames with G1 = world: G2 = T_K2, G3 = T_K2 T_K3, G4 = T_K2 T_K3 T_K4; closure G4 T_K1 = I
g_frames = dh_frames(b2_rows[1:])
assert (g_frames[3] * dh(*b2_rows[0])).applyfunc(sp.expand) == sp.eye(4), "B2 does not close"
# B2's J4 axis (z of G4) must be B1's J4 axis (z of F3)
assert axis_of(g_frames[3])[0] == ben_axes[3][0] and axis_of(g_frames[3])[1] == ben_axes[3][1]
J2, J3, J4 = ben_axes[1], ben_axes[2], ben_axes[3]
J6, J5 = axis_of(g_frames[1]), axis_of(g_frames[2])
GOLDBERG_5R = mechanism(
    "goldberg_5r.yaml", name="Goldberg 5R linkage",
    cite="Goldberg 1943; Baker 1979",
    why="Built from two Bennett loops: 2 equations dependent, mobility 1 against -1.",
    description="Two Bennett linkages sharing a link and its two hinges: the shared link is removed "
                "and the two links on the common hinge are fused, leaving a movable 5R loop. "
                "Kutzbach gives 24 - 25 = -1, it moves with 1 dof, so 2 equations are dependent; the "
                "Bennett conditions hold exactly in rationals.",
    source="M. Goldberg, \"New five-bar and six-bar linkages in three dimensions\", Trans. ASME "
           "65, 649-661, 1943; J. E. Baker, Mech. Mach. Theory 14, 239-253, 1979.",
    bodies=["ground", "link23", "link34", "link45", "link56"],
    joints=[R("J2", "ground", "link23", *J2), R("J3", "link23", "link34", *J3),
            R("J4", "link34", "link45", *J4), R("J5", "link45", "link56", *J5),
            R("J6", "link56", "ground", *J6)],
    mobility=1, count=-1,
    params=["Bennett B1 = bennett.yaml (hinges J1..J4, links (1, alpha), (3/4, beta) alternating);",
            "Bennett B2: hinges J4, J1, J6, J5 with links (3/4, beta) [shared with B1: J4 -> J1],",
            "(10/17, alpha'), (3/4, beta), (10/17, alpha'); tan(alpha'/2) = 1/4, "
            "10/17 / sin(alpha') = 3/4 / sin(beta);",
            "B2 angles tan(th/2) = 7/3 at J4, -3 at J1 (product -7); the ground fuses B1's link "
            "J1-J2 with B2's link J1-J6; J1 and the shared link are then dropped"])


# Bricard line-symmetric 6R: hinges 4, 5, 6 are the images of 1, 2, 3 under the half-turn about z
def half_turn(v):
    return vec(-v[0], -v[1], v[2])


BR_LINES = [(p3(1, 0, 0), p3(0, 1, 2)), (p3(2, 1, 1), p3(1, 0, 1)), (p3(0, 2, 1), p3(1, 1, 0))]
br_axes = BR_LINES + [(half_turn(p), half_turn(u)) for p, u in BR_LINES]
links = ["ground", "link1", "link2", "link3", "link4", "link5"]
BRICARD_LINE_SYMMETRIC = mechanism(
    "bricard_line_symmetric.yaml", name="Bricard line-symmetric 6R linkage",
    cite="Bricard 1897, 1927; Baker 1980",
    why=("The half-turn symmetry of the six hinges makes 1 equation dependent: mobility 1 against "
         "0."),
    description="A 6R loop whose hinges 4, 5, 6 are the half-turn images of hinges 1, 2, 3 about "
                "the z axis (exact in rationals): Bricard's line-symmetric case, which moves with "
                "1 dof although the count is 30 - 30 = 0, so one equation is dependent.",
    source="R. Bricard, \"Memoire sur la theorie de l'octaedre articule\", J. Math. Pures Appl. "
           "(5) 3, 113-148, 1897, and Lecons de cinematique, t. II, 1927; J. E. Baker, \"An "
           "analysis of the Bricard linkages\", Mech. Mach. Theory 15, 267-286, 1980.",
    bodies=links,
    joints=[R(f"J{i + 1}", links[i], links[(i + 1) % 6], *br_axes[i]) for i in range(6)],
    mobility=1, count=0,
    params=["hinges 1-3: (1,0,0) along (0,1,2); (2,1,1) along (1,0,1); (0,2,1) along (1,1,0);",
            "hinges 4-6: their images under the half-turn (x, y, z) -> (-x, -y, z)"])

SARRUS = mechanism(
    "sarrus.yaml", name="Sarrus linkage",
    cite="Sarrus 1853",
    why="Both legs resist the moment about z: one repeated wrench, mobility 1 against 0.",
    description="A top plate joined to the ground by two hinged legs, each of three parallel "
                "hinges, the two legs' hinge directions perpendicular: the top can only translate "
                "along z, 1 dof, although the count is 30 - 30 = 0 (1 dependent equation).",
    source="P. F. Sarrus, \"Note sur la transformation des mouvements rectilignes alternatifs, en "
           "mouvements circulaires; et reciproquement\", C. R. Acad. Sci. Paris 36, 1036-1038, "
           "1853; J. M. McCarthy and G. S. Soh, Geometric Design of Linkages, 2nd ed. (Springer, "
           "2011).",
    bodies=["ground", "legA1", "legA2", "top", "legB2", "legB1"],
    joints=[R("A1", "ground", "legA1", p3(0, -1, 0), p3(1, 0, 0)),
            R("A2", "legA1", "legA2", p3(0, Q(-3, 2), Q(1, 2)), p3(1, 0, 0)),
            R("A3", "legA2", "top", p3(0, -1, 1), p3(1, 0, 0)),
            R("B3", "top", "legB2", p3(1, 0, 1), p3(0, 1, 0)),
            R("B2", "legB2", "legB1", p3(Q(3, 2), 0, Q(1, 2)), p3(0, 1, 0)),
            R("B1", "legB1", "ground", p3(1, 0, 0), p3(0, 1, 0))],
    mobility=1, count=0,
    params=["leg A hinges along x at y = -1, -3/2, -1 (z = 0, 1/2, 1); leg B hinges along y "
            "at x = 1, 3/2, 1"])

RSSR = mechanism(
    "rssr.yaml", name="RSSR spatial four-bar",
    cite="Taghirad 2013 ch. 1; Gogu 2005",
    why=("Agree (2), but one is the idle spin of the coupler about the line through its two ball "
         "joints: effective mobility 1."),
    description="Crank and rocker on skew hinges joined by a coupler with a ball joint at each end: "
                "18 - 16 = 2, but one of the two is the coupler spinning about the line through its "
                "two ball centres, an idle freedom; the effective mobility (crank to rocker) is 1.",
    source="H. D. Taghirad, Parallel Robots (CRC, 2013), ch. 1 (a link between two spherical "
           "joints has a passive dof about the line through them); G. Gogu, \"Mobility of "
           "mechanisms: a critical review\", Mech. Mach. Theory 40, 1068-1097, 2005.",
    bodies=["ground", "crank", "coupler", "rocker"],
    joints=[R("R1", "ground", "crank", p3(0, 0, 0), p3(0, 0, 1)),
            S("S1", "crank", "coupler", p3(1, 0, Q(1, 2))),
            S("S2", "coupler", "rocker", p3(2, 3, 1)),
            R("R2", "rocker", "ground", p3(3, 3, 0), p3(1, 0, 0))],
    mobility=2, idle=1, count=2)

DOOR_TWO_HINGES = mechanism(
    "door_two_hinges.yaml", name="Door on two coaxial hinges",
    cite="closed-form; Gogu 2005",
    why=("The second hinge on the same axis repeats all 5 equations of the first: mobility 1 "
         "against -4."),
    description="A door hung on two revolute hinges on one axis: 6 - 10 = -4, yet it swings with "
                "1 dof, so 5 of the 10 equations repeat the other hinge's (exact: the same axis). "
                "The swing is the door's own output motion, not an idle freedom (the door is a "
                "terminal body with one neighbour, like a body on a single hinge).",
    source="Closed-form counting (Kutzbach): each hinge alone permits exactly the rotation about "
           "the common axis, so the second hinge's 5 equations repeat the first's, rank 5; on "
           "redundant constraints and overconstrained mechanisms see G. Gogu, \"Mobility of "
           "mechanisms: a critical review\", Mech. Mach. Theory 40, 1068-1097, 2005.",
    bodies=["ground", "door"],
    joints=[R("lower", "ground", "door", p3(0, 0, 0), p3(0, 0, 1)),
            R("upper", "ground", "door", p3(0, 0, 2), p3(0, 0, 1))],
    mobility=1, count=-4)

SPHERICAL_4R = mechanism(
    "spherical_4r.yaml", name="Spherical four-bar (4R with concurrent axes)",
    cite="Chiang 1988",
    why=("All axes through one point: the 3 forces at the centre are carried round the loop, "
         "mobility 1 against -2."),
    description="Four hinges whose axes all pass through one point: every link moves on a sphere, "
                "so the loop behaves as a planar four-bar does, 1 dof, while Kutzbach gives 18 - 20 "
                "= -2; the 3 dependent equations are the forces at the common centre.",
    source="C. H. Chiang, Kinematics of Spherical Mechanisms (Cambridge University Press, 1988); "
           "J. M. McCarthy and G. S. Soh, Geometric Design of Linkages, 2nd ed. (Springer, 2011).",
    bodies=["ground", "link1", "link2", "link3"],
    joints=[R("J1", "ground", "link1", p3(0, 0, 0), p3(0, 0, 1)),
            R("J2", "link1", "link2", p3(0, 0, 0), p3(1, 0, 2)),
            R("J3", "link2", "link3", p3(0, 0, 0), p3(1, 2, 2)),
            R("J4", "link3", "ground", p3(0, 0, 0), p3(0, 1, 2))],
    mobility=1, count=-2)

SPATIAL_4R_GENERIC = mechanism(
    "spatial_4r_generic.yaml", name="Generic spatial 4R loop",
    cite="Delassus 1922",
    why=("No special geometry: rigid (0); a loop cannot have negative mobility, so 2 equations are"
         " dependent whatever the geometry."),
    description="Four hinges on four skew lines with no special geometry: a loop of 4 hinges has "
                "4 joint rates against 6 closure equations, so it is rigid, mobility 0, rank 18, "
                "and Kutzbach's -2 means 2 of the 20 equations are dependent whatever the geometry "
                "(only the planar, spherical and Bennett 4R loops move).",
    source="E. Delassus, \"Les chaines articulees fermees et deformables a quatre membres\", "
           "Bull. Sci. Math. (2) 46, 283-304, 1922 (the only movable 4R loops are the planar, "
           "spherical and Bennett ones); closed form: mobility = 4 - rank of the 6 x 4 loop "
           "Jacobian = 0.",
    bodies=["ground", "link1", "link2", "link3"],
    joints=[R("J1", "ground", "link1", p3(0, 0, 0), p3(0, 0, 1)),
            R("J2", "link1", "link2", p3(1, 0, 0), p3(0, 1, 1)),
            R("J3", "link2", "link3", p3(1, 2, 1), p3(1, 0, 2)),
            R("J4", "link3", "ground", p3(0, 2, -1), p3(1, 1, 0))],
    mobility=0, count=-2)

# Stewart-Gough 6-UPS: base hexagon at 120k +- gamma (radius 1), platform hexagon at 60 + 120k -+
# gamma (radius 1/2) in a general pose; the U's first axis is the base tangent, its second axis is
# normal to both the first and the leg
SG_GAMMA = ht(Q(1, 5))                         # sin 5/13, cos 12/13 (22.6 degrees)
SG_ROT = rot_x(SG_GAMMA)                       # the platform tilted about x
SG_TRANS = p3(Q(1, 10), Q(-1, 10), 1)
DEG60 = (Q(1, 2), SQRT3 / 2)
base_ang, plat_ang = [], []
for c in (ZERO, DEG120, DEG240):
    base_ang += [add(c, SG_GAMMA), add(add(c, DEG120), neg(SG_GAMMA))]
    plat_ang += [add(add(c, DEG60), neg(SG_GAMMA)), add(add(c, DEG60), SG_GAMMA)]
bodies, joints = ["ground"], []
for k in range(6):
    cb, sb = base_ang[k]
    b = p3(cb, sb, 0)
    cp, sp_ = plat_ang[k]
    p = (SG_TRANS + SG_ROT * p3(cp / 2, sp_ / 2, 0)).applyfunc(sp.expand)
    leg = (p - b).applyfunc(sp.expand)
    tangent = p3(-sb, cb, 0)
    normal = cross(leg, tangent)
    cyl, pis = f"cylinder{k + 1}", f"piston{k + 1}"
    bodies += [cyl, pis]
    joints += [U(f"U{k + 1}", "ground", cyl, b, [tangent, normal]),
               P(f"P{k + 1}", cyl, pis, leg),
               S(f"S{k + 1}", pis, "platform", p)]
bodies.append("platform")
STEWART_GOUGH_6UPS = mechanism(
    "stewart_gough_6ups.yaml", name="Stewart-Gough platform (6-UPS)",
    cite="Stewart 1965; Lynch & Park 2.2.1",
    why="Agree: general pose, and the universal joints leave no leg spin.",
    description="A platform on six extensible legs, each a universal joint on the base, a slider "
                "and a ball joint on the platform: 13 moving bodies (78 freedoms) against 72 "
                "equations, 6 dof, none idle (the universal joint stops the leg's spin). The "
                "hexagons use sqrt(3); the pose is general, so no exact special condition is needed.",
    source=f"D. Stewart, \"A platform with six degrees of freedom\", Proc. IMechE 180(1), "
           f"371-386, 1965; V. E. Gough and S. G. Whitehall, \"Universal tyre test machine\", "
           f"Proc. 9th Int. Tech. Congress FISITA, 117-137, 1962; {MR}, sec. 2.2.1 (6-UPS: 6 dof; "
           f"6-SPS: 12 with 6 leg spins).",
    bodies=bodies, joints=joints, mobility=6, count=6,
    params=["base: radius 1 at 120k +- gamma; platform: radius 1/2 at 60 + 120k -+ gamma,",
            "tan(gamma/2) = 1/5 (cos 12/13, sin 5/13); platform tilted about x by the same angle",
            "and moved to (1/10, -1/10, 1); U axes: the base tangent, then leg x tangent"])

# Delta (Clavel) with the parallelograms' rods on spherical joints, home pose
DL_R, DL_L, DL_r, DL_w = Q(1, 5), Q(1, 4), Q(1, 20), Q(1, 20)
DL_ARM = (Q(4, 5), Q(3, 5))         # arm down by atan(3/4): elbow radial 2/5, z -3/20
DL_DROP = Q(84, 100)                # rod: radial run 35/100, drop 84/100, length 91/100
bodies, joints = ["ground"], []
arms, rods = [], []
for k, c in enumerate((ZERO, DEG120, DEG240), start=1):
    e = p3(c[0], c[1], 0)
    t = p3(-c[1], c[0], 0)
    elbow = DL_R * e + DL_L * p3(DL_ARM[0] * c[0], DL_ARM[0] * c[1], -DL_ARM[1])
    z_plat = elbow[2] - DL_DROP
    plat = DL_r * e + p3(0, 0, z_plat)
    arm = f"arm{k}"
    arms.append(arm)
    joints.append(R(f"R{k}", "ground", arm, (DL_R * e).applyfunc(sp.expand), t))
    for side, sgn in (("a", 1), ("b", -1)):
        rod = f"rod{k}{side}"
        rods.append(rod)
        joints += [S(f"S{k}{side}_arm", arm, rod, (elbow + sgn * DL_w * t).applyfunc(sp.expand)),
                   S(f"S{k}{side}_platform", rod, "platform",
                     (plat + sgn * DL_w * t).applyfunc(sp.expand))]
bodies += arms + rods + ["platform"]
DELTA = mechanism(
    "delta.yaml", name="Delta robot with spherical-jointed parallelograms",
    cite="Clavel 1988; FIELD.md; Lynch & Park 2.2.1",
    why=("Agree (9), but 6 are the idle spins of the rods between their ball joints: effective "
         "mobility 3."),
    description="Clavel's Delta: three arms on base hinges, each carrying a parallelogram of two "
                "rods with ball joints at both ends to the platform: 10 moving bodies (60 freedoms) "
                "against 51 equations, 9 = 3 platform translations + 6 idle spins of the rods about "
                "their own axes. The 120-degree layout uses sqrt(3); the home pose is not singular "
                "and no exact special condition is needed for this count.",
    source=f"R. Clavel, \"DELTA, a fast robot with parallel geometry\", Proc. 18th Int. Symp. "
           f"Industrial Robots, 91-100, 1988; shared/notes/FIELD.md (count 9 = 3 + 6 idle rod "
           f"spins); {MR}, sec. 2.2.1 (the Delta robot: Grubler's count includes the spins of the "
           f"spherical-jointed parallelogram links); H. D. Taghirad, Parallel Robots (CRC, 2013), "
           f"ch. 1 (passive dof of a link between two spherical joints).",
    bodies=bodies, joints=joints, mobility=9, idle=6, count=9,
    params=["base radius 1/5, arm 1/4 down at cos 4/5, sin 3/5, platform radius 1/20, rods 91/100",
            "(radial run 35/100, drop 84/100), rod pairs 1/10 apart along the hinge; home pose"])

# 3-RPS (Lee & Shah): base radius 1, platform radius 1/2 at height 1, home pose
bodies, joints = ["ground"], []
for k, c in enumerate((PLUS90, add(PLUS90, DEG120), add(PLUS90, DEG240)), start=1):
    b = p3(c[0], c[1], 0)
    p = p3(c[0] / 2, c[1] / 2, 1)
    t = p3(-c[1], c[0], 0)
    cyl, pis = f"cylinder{k}", f"piston{k}"
    bodies += [cyl, pis]
    joints += [R(f"R{k}", "ground", cyl, b, t),
               P(f"P{k}", cyl, pis, (p - b).applyfunc(sp.expand), ((b + p) / 2).applyfunc(sp.expand)),
               S(f"S{k}", pis, "platform", p)]
bodies.append("platform")
RPS_3 = mechanism(
    "rps_3.yaml", name="3-RPS parallel manipulator",
    cite="Lee & Shah 1988",
    why="Agree: the home pose is not singular.",
    description="A platform on three legs, each a base hinge tangent to the base circle, a slider "
                "and a ball joint: 7 moving bodies (42 freedoms) against 39 equations, 3 dof (heave, "
                "pitch and roll, with coupled parasitic motions). The 120-degree layout uses "
                "sqrt(3); the home pose is not singular.",
    source="K.-M. Lee and D. K. Shah, \"Kinematic analysis of a three-degrees-of-freedom "
           "in-parallel actuated manipulator\", IEEE J. Robotics Automation 4(3), 354-360, 1988.",
    bodies=bodies, joints=joints, mobility=3, count=3,
    params=["base radius 1 at 90, 210, 330 deg; platform radius 1/2 at height 1; hinges tangent"])


#: The generated catalog, in the order of docs/catalog.md.
CATALOG = (
    BODY_ON_REVOLUTE_PLANAR,
    BODY_ON_REVOLUTE_SPATIAL,
    FOUR_BAR_PLANAR,
    FOUR_BAR_SPATIAL_PARALLEL,
    PUMA560_HELD,
    PUMA560_HELD_WRIST_SINGULAR,
    WAM_HELD,
    GRASP_PLANAR_THREE_CONTACTS_LOCKED,
    GRASP_SPATIAL_TWO_CONTACTS_LOCKED,
    SLIDER_CRANK,
    WATT_SIX_BAR,
    STEPHENSON_SIX_BAR,
    DOUBLE_PARALLELOGRAM,
    FOUR_BAR_CHANGE_POINT,
    PARALLELOGRAM_FLAT,
    PLANAR_5R,
    PLANAR_2R_ARM,
    PLANAR_3RPR,
    BENNETT,
    GOLDBERG_5R,
    BRICARD_LINE_SYMMETRIC,
    SARRUS,
    RSSR,
    DOOR_TWO_HINGES,
    SPHERICAL_4R,
    SPATIAL_4R_GENERIC,
    STEWART_GOUGH_6UPS,
    DELTA,
    RPS_3,
)
