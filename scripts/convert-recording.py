#!/usr/bin/python3
"""Converts a recording of the earlier format (wvbi before the bridge axis:
t_s,id,type,vclass,edge,lane,pos_m,speed_ms,lat_m,length_m on the six edges of
sumo-net/) into today's network-independent one
(t_s,id,type,vclass,direction,lane,x_m,e_m,speed_ms,length_m,lat_m, the road's
lanes first). It maps as wvbi did then, so the converted file replays to the
bytes the old recording gave (docs/formats.md, "Recorded traffic").

usage: convert-recording.py OLD.csv NEW.csv [--deck-length 2643] [--platform-upstream 340]
       [--platform-downstream 340] [--lanes-per-direction 3] [--lane-width 3.65] [--median 6]
       [--right-hand]

The geometry options are the scenario's bridge.deck values (the defaults are
the shipped ones; the deck length is the modes', 2643 m for queensferry-like).
"""
import argparse
import csv
import sys

EDGES = ["west_f", "deck_f", "east_f", "east_b", "deck_b", "west_b"]
OLD = ["t_s", "id", "type", "vclass", "edge", "lane", "pos_m", "speed_ms", "lat_m", "length_m"]
NEW = ["t_s", "id", "type", "vclass", "direction", "lane", "x_m", "e_m", "speed_ms", "length_m", "lat_m"]


def g(x):
    return "%.17g" % x


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--deck-length", type=float, default=2643.0)
    ap.add_argument("--platform-upstream", type=float, default=340.0)
    ap.add_argument("--platform-downstream", type=float, default=340.0)
    ap.add_argument("--lanes-per-direction", type=int, default=3)
    ap.add_argument("--lane-width", type=float, default=3.65)
    ap.add_argument("--median", type=float, default=6.0)
    ap.add_argument("--right-hand", action="store_true")
    a = ap.parse_args()
    P, L, Q, n = a.platform_upstream, a.deck_length, a.platform_downstream, a.lanes_per_direction
    x0 = [-P, 0.0, L, L + Q, L, 0.0]
    side = -1.0 if a.right_hand else 1.0
    # the lane centres as the scenario computes them (bridge.deck, docs/scenario.md)
    lane_e = {}
    for d in (1, -1):
        for i in range(n):
            e = a.median / 2 + ((n - i) - 0.5) * a.lane_width
            lane_e[(d, i)] = (side if d > 0 else -side) * e
    with open(a.old, newline="") as f:
        rows = list(csv.reader(f))
    if not rows or rows[0] != OLD:
        sys.exit("%s:1: expected the columns %s" % (a.old, ",".join(OLD)))
    out = [NEW]
    for e in sorted(set(lane_e.values())):
        out.append(["", "lane", "", "", "", "", "", g(e), "", "", ""])
    for no, r in enumerate(rows[1:], 2):
        if len(r) != len(OLD):
            sys.exit("%s:%d: expected %d fields, found %d" % (a.old, no, len(OLD), len(r)))
        t, vid, typ, vcl, edge, lane, pos, speed, lat, length = r
        if vid == "-":
            out.append([t, "-"] + [""] * 9)
            continue
        if edge not in EDGES:
            sys.exit("%s:%d: edge: expected one of %s, found %s" % (a.old, no, " ".join(EDGES), edge))
        k = EDGES.index(edge)
        d = 1 if k < 3 else -1
        # wvbi's arithmetic then: front = x0 + dir pos, centroid half the length behind
        x = x0[k] + d * float(pos)
        x -= d * 0.5 * float(length)
        li = int(float(lane))
        li = min(max(li, 0), n - 1)
        out.append([t, vid, typ, vcl, str(d), str(int(float(lane))), g(x), g(lane_e[(d, li)]), speed, length, lat])
    with open(a.new, "w", newline="") as f:
        csv.writer(f, lineterminator="\n").writerows(out)
    print("wrote %s: %d rows" % (a.new, len(out) - 1))


if __name__ == "__main__":
    main()
