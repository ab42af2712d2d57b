"""The bodies a bench clip is rendered on (scripts/bench_wide.sh, bench_smooth.sh): a MakeHuman body
drawn from the clip's name (gender, weight, muscle, height), so a clip keeps its body whatever else
a bench holds, and a procedural body of a drawn height. `python3 bench_bodies.py CLIP` prints both."""
import random
import sys
import zlib


def bodies(clip):
    rng = random.Random(zlib.crc32(clip.encode()))
    mh = "makehuman:gender=%.2f,weight=%.2f,muscle=%.2f,height=%.2f" % (
        rng.random(), rng.uniform(0.1, 0.9), rng.uniform(0.0, 0.5), rng.uniform(1.55, 1.95))
    proc = "procedural:height=%.2f" % rng.uniform(1.55, 1.95)
    return mh, proc


if __name__ == "__main__":
    print(*bodies(sys.argv[1]))
