"""Regenerates map-0.txt .. map-3.txt of the paper world (scenarios/worlds/paper).

The 100x100 world is drawn as free rectangles carved out of solid wall and
then cut into four 50x50 maps: 0 top-left, 1 top-right, 2 bottom-left,
3 bottom-right. Rows and columns are global, row 0 at the top. Run with
python3 from any directory; it writes beside itself. points.txt is
written by hand.
"""
import os

N = 100
world = [['#'] * N for _ in range(N)]


def carve(r0, r1, c0, c1):
    """Free the cells of rows r0..r1 and columns c0..c1 (inclusive)."""
    for r in range(r0, r1 + 1):
        for c in range(c0, c1 + 1):
            world[r][c] = '.'


# The ring hallway, 4 cells wide; it crosses each map border once.
carve(20, 23, 20, 79)   # north hall (maps 0, 1)
carve(76, 79, 20, 79)   # south hall (maps 2, 3)
carve(20, 79, 20, 23)   # west hall (maps 0, 2)
carve(20, 79, 76, 79)   # east hall (maps 1, 3)

# Map 0 (top-left).
carve(1, 17, 1, 33)     # lab
carve(18, 19, 30, 32)   #   door to the north hall
carve(1, 17, 36, 48)    # copy room
carve(18, 19, 41, 43)   #   door to the north hall
carve(20, 48, 1, 17)    # west office
carve(30, 32, 18, 19)   #   door to the west hall
carve(26, 48, 26, 33)   # meeting room
carve(35, 37, 24, 25)   #   door to the west hall
carve(26, 48, 36, 48)   # store (entered from map 1 only)
carve(36, 38, 49, 50)   #   door to the office in map 1

# Map 1 (top-right).
carve(1, 17, 51, 73)    # kitchen
carve(18, 19, 60, 62)   #   door to the north hall
carve(1, 17, 76, 98)    # server room
carve(18, 19, 76, 78)   #   door to the north hall
carve(20, 48, 82, 98)   # east office
carve(33, 35, 80, 81)   #   door to the east hall
carve(26, 48, 51, 73)   # office
carve(24, 25, 64, 66)   #   door to the north hall
carve(49, 50, 60, 62)   #   door to the workshop in map 3

# Map 2 (bottom-left).
carve(51, 79, 1, 17)    # library
carve(64, 66, 18, 19)   #   door to the west hall
carve(51, 73, 26, 48)   # lounge
carve(56, 58, 24, 25)   #   door to the west hall
carve(60, 62, 49, 50)   #   door to the workshop in map 3
carve(82, 98, 1, 48)    # classroom
carve(80, 81, 30, 32)   #   door to the south hall

# Map 3 (bottom-right).
carve(51, 73, 51, 73)   # workshop (no door to the halls)
carve(51, 79, 82, 98)   # reception
carve(62, 64, 80, 81)   #   door to the east hall
carve(82, 98, 51, 98)   # target room
carve(80, 81, 77, 79)   #   door to the south hall

here = os.path.dirname(os.path.abspath(__file__))
for m, (r0, c0) in enumerate([(0, 0), (0, 50), (50, 0), (50, 50)]):
    with open(os.path.join(here, 'map-%d.txt' % m), 'w') as f:
        for r in range(r0, r0 + 50):
            f.write(''.join(world[r][c0:c0 + 50]) + '\n')
