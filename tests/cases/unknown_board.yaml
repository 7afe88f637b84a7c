# A board name that is not in boards/: a harness error naming the line and the known boards.
duration_s: 1
board: paper-rig2
