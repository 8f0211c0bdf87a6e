#!/usr/bin/python3
"""Writes other.nod.xml and other.edg.xml: the shipped corridor's bridge in
another network (tests/cli/test_network.sh, docs/traffic.md "Verification").

- other edge ids, and the whole network turned by atan(3/4) and moved to
  (1000, 500): cos and sin are 0.8 and 0.6, so every point keeps 4 decimals;
- a curved approach beyond the west platform (20 m straight, then an arc of
  300 m radius: the junction at the platform's end is a straight one);
- the deck in three edges per direction with a junction between them;
- an on-ramp joining the forward carriageway on the upstream platform;
- a parallel road 26 m beside the deck axis and a road passing 10 m under
  the deck at x = 1300.
Coordinates below are (u along the deck from A1, v across, +v left of A1 -> A2).
"""
import math

O = (1000.0, 500.0)
C, S = 0.8, 0.6


def xy(u, v):
    return O[0] + u * C - v * S, O[1] + u * S + v * C


def node(nid, u, v, z=0.0):
    x, y = xy(u, v)
    return '    <node id="%s" x="%.4f" y="%.4f" z="%.4f"/>' % (nid, x, y, z)


def shape(points):
    return " ".join("%.4f,%.4f" % xy(u, v) for u, v in points)


def arc(u0, v0, r, length, n, sign):
    """20 m straight from (u0, v0) towards -u, then an arc turning towards sign*v, radius r."""
    pts = [(u0, v0)]
    u0 -= 20.0
    for k in range(n + 1):
        a = length / r * k / n
        pts.append((u0 - r * math.sin(a), v0 + sign * r * (1 - math.cos(a))))
    return pts


nodes = [
    node("Nf", *arc(-340, 3, 300, 400, 1, 1)[-1]), node("Wf", -340, 3), node("Rf", -200, 3), node("A1f", 0, 3),
    node("J1f", 900, 3), node("J2f", 1800, 3), node("A2f", 2643, 3), node("Ef", 2983, 3),
    node("Eb", 2983, -3), node("A2b", 2643, -3), node("J2b", 1800, -3), node("J1b", 900, -3), node("A1b", 0, -3),
    node("Wb", -340, -3), node("Nb", *arc(-340, -3, 300, 400, 1, -1)[-1]),
    node("R0", -700, 90),
    node("P0", -340, 26), node("P1", 2983, 26),
    node("U0", 1300, -300, -10.0), node("U1", 1300, 300, -10.0),
]
lanes = 'numLanes="3" speed="33.33" width="3.65" spreadType="right"'
fwd_in = arc(-340, 3, 300, 400, 24, 1)[::-1]
bwd_out = arc(-340, -3, 300, 400, 24, -1)
edges = [
    '    <edge id="approach_in" from="Nf" to="Wf" %s shape="%s"/>' % (lanes, shape(fwd_in)),
    '    <edge id="plat_w1" from="Wf" to="Rf" %s/>' % lanes,
    '    <edge id="plat_w2" from="Rf" to="A1f" %s/>' % lanes,
    '    <edge id="span1f" from="A1f" to="J1f" %s/>' % lanes,
    '    <edge id="span2f" from="J1f" to="J2f" %s/>' % lanes,
    '    <edge id="span3f" from="J2f" to="A2f" %s/>' % lanes,
    '    <edge id="plat_ef" from="A2f" to="Ef" %s/>' % lanes,
    '    <edge id="plat_eb" from="Eb" to="A2b" %s/>' % lanes,
    '    <edge id="span3b" from="A2b" to="J2b" %s/>' % lanes,
    '    <edge id="span2b" from="J2b" to="J1b" %s/>' % lanes,
    '    <edge id="span1b" from="J1b" to="A1b" %s/>' % lanes,
    '    <edge id="plat_wb" from="A1b" to="Wb" %s/>' % lanes,
    '    <edge id="approach_out" from="Wb" to="Nb" %s shape="%s"/>' % (lanes, shape(bwd_out)),
    '    <edge id="slip" from="R0" to="Rf" numLanes="1" speed="22.22" width="3.65" spreadType="center" shape="%s"/>'
    % shape([(-700, 90), (-450, 40), (-300, 18), (-200, 14.5)]),
    '    <edge id="side_e" from="P0" to="P1" numLanes="1" speed="13.89" width="3.5"/>',
    '    <edge id="side_w" from="P1" to="P0" numLanes="1" speed="13.89" width="3.5"/>',
    '    <edge id="low_n" from="U0" to="U1" numLanes="1" speed="13.89" width="3.5"/>',
    '    <edge id="low_s" from="U1" to="U0" numLanes="1" speed="13.89" width="3.5"/>',
]
with open("other.nod.xml", "w") as f:
    f.write('<?xml version="1.0" encoding="UTF-8"?>\n<!-- written by make.py -->\n<nodes>\n%s\n</nodes>\n' % "\n".join(nodes))
with open("other.edg.xml", "w") as f:
    f.write('<?xml version="1.0" encoding="UTF-8"?>\n<!-- written by make.py -->\n<edges>\n%s\n</edges>\n' % "\n".join(edges))
