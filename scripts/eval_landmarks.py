#!/usr/bin/env python3
"""Compare detected landmarks with reference landmarks.

Usage:
  eval_landmarks.py PRED.json REF.json [--mesh MESH.obj] [--json]
                    [--names all|geometric|texture]

Prints, per landmark, the NME (distance / reference inter-ocular distance,
in %), the method's bounding-box measure (per-axis offsets / the mesh's
bounding-box width, height and depth, root of the sum of squares, in %) and
the distance in mesh units, then mean and max. The mesh is --mesh or the OBJ
named by REF's "mesh" field next to REF; when that one is not found the
bounding-box column is skipped with a note. Landmarks null in REF are
skipped; null or absent in PRED but not in REF are reported as missing.
--names limits the evaluation to the 13 geometric or the 8 texture
landmarks (default: every name in REF). --json prints the results as JSON.

Exit status: 0 when evaluated (missing points included), 2 on real errors
(unreadable or malformed files, no eye corners in REF, --mesh unreadable).
Runs with /usr/bin/python3 (numpy); the measures live in landmark_eval.py.
"""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import landmark_eval as le  # noqa: E402


def parse_args(argv):
    """argv -> argparse namespace."""
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('pred', help='detected landmarks (facerig detect output)')
    ap.add_argument('ref', help='reference landmarks (*.landmarks.json)')
    ap.add_argument('--mesh', help='OBJ for the bounding-box measure (default: REF\'s "mesh")')
    ap.add_argument('--json', action='store_true', help='print machine-readable results')
    ap.add_argument('--names', choices=sorted(le.NAME_SETS),
                    help='landmarks to evaluate (default: all in REF)')
    return ap.parse_args(argv)


def report_text(result):
    """evaluate_files() result -> the human-readable report (table, mean/max,
    missing and skipped points, notes)."""
    points, summary = result['points'], result['summary']
    rows = [[name, le.fmt(p['nme']), le.fmt(p['bbox']), le.fmt(p['dist'], 4)]
            for name, p in points.items()]
    rows += [[name, 'missing', 'missing', '-'] for name in result['missing']]
    if points:
        rows.append(['mean', le.fmt(summary['nme_mean']), le.fmt(summary['bbox_mean']), ''])
        rows.append(['max', le.fmt(summary['nme_max']), le.fmt(summary['bbox_max']), ''])
    lines = [le.format_table(['landmark', 'NME %', 'bbox %', 'dist'], rows),
             'inter-ocular distance %.4g; %d evaluated, %d missing'
             % (result['iod'], summary['count'], summary['missing'])]
    if result['skipped']:
        lines.append('skipped (null in reference): ' + ', '.join(result['skipped']))
    lines += ['note: ' + n for n in result['notes']]
    return '\n'.join(lines)


def main(argv):
    """Run the evaluation; returns the exit status."""
    args = parse_args(argv)
    if args.mesh is not None and not os.path.isfile(args.mesh):
        print('eval_landmarks: --mesh %s: no such file' % args.mesh, file=sys.stderr)
        return 2
    try:
        names = le.NAME_SETS[args.names] if args.names else None
        result = le.evaluate_files(args.pred, args.ref, args.mesh, names)
    except ValueError as e:
        print('eval_landmarks: %s' % e, file=sys.stderr)
        return 2
    print(json.dumps(result, indent=1) if args.json else report_text(result))
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
