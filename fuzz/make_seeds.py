#!/usr/bin/python3
"""Writes the seed corpora of the fuzz harnesses: <out>/<reader>/ per reader.

Seeds come from the real third-party files in the shared data directory (cut down where a
whole file would make each execution slow), from files the project generates (a directory of
`safevln gen houses` output, the shipped model checkpoints) and from the small hand-written
seeds committed under fuzz/corpus/<reader>/ (libFuzzer reads that directory directly).

Usage: make_seeds.py --data DIR --out DIR [--houses DIR] [--models DIR]
"""
import argparse
import glob
import gzip
import json
import os
import shutil


def write(out, reader, name, data):
    d = os.path.join(out, reader)
    os.makedirs(d, exist_ok=True)
    mode = "wb" if isinstance(data, bytes) else "w"
    with open(os.path.join(d, name), mode) as f:
        f.write(data)


def read(path):
    with open(path, "rb") as f:
        data = f.read()
    return gzip.decompress(data) if data[:2] == b"\x1f\x8b" else data


def json_seeds(out, reader, name, doc):
    """The document as plain JSON and gzipped (the readers undo gzip by its magic)."""
    text = json.dumps(doc).encode()
    write(out, reader, name + ".json", text)
    write(out, reader, name + ".json.gz", gzip.compress(text, mtime=0))


def small_vocab_episodes(doc, episodes):
    """`episodes` with the vocabulary cut to the words their tokens use (the 2504-word one
    would make every seed 130 kB), tokens renumbered to match."""
    vocab = doc["instruction_vocab"]
    words = vocab["word_list"]
    used = sorted({t for e in episodes for t in e["instruction"]["instruction_tokens"]} | {0, 1})
    index = {old: new for new, old in enumerate(used)}
    small = [words[i] for i in used]
    cut = []
    for e in episodes:
        tokens = [index[t] for t in e["instruction"]["instruction_tokens"]]
        cut.append(dict(e, instruction=dict(e["instruction"], instruction_tokens=tokens)))
    new_vocab = dict(vocab, word_list=small, itos=small, num_vocab=len(small),
                     word2idx_dict={w: i for i, w in enumerate(small)},
                     stoi={w: i for i, w in enumerate(small)})
    return dict(doc, episodes=cut, instruction_vocab=new_vocab)


def r2r_seeds(out, data):
    r2r = os.path.join(data, "r2r-ce")
    episodes = json.loads(read(os.path.join(r2r, "val_unseen.json.gz")))
    first = episodes["episodes"][:2]
    json_seeds(out, "episodes", "val_unseen_2", small_vocab_episodes(episodes, first))
    no_vocab = {k: v for k, v in episodes.items() if k != "instruction_vocab"}
    json_seeds(out, "episodes", "no_vocab", dict(no_vocab, episodes=first))
    gt = json.loads(read(os.path.join(r2r, "val_unseen_gt.json.gz")))
    keys = list(gt)[:3]
    for n in (1, 3):
        json_seeds(out, "ground_truth", "val_unseen_gt_%d" % n, {k: gt[k] for k in keys[:n]})
    for path in glob.glob(os.path.join(r2r, "connectivity", "*_connectivity.json")):
        write(out, "connectivity", os.path.basename(path), read(path))
        graph = json.loads(read(path))
        name = os.path.basename(path).replace(".json", "_first4.json")
        write(out, "connectivity", name, json.dumps(graph[:4]))


def scene_seeds(out, data):
    scenes = os.path.join(data, "scenes")
    for path in glob.glob(os.path.join(scenes, "*.glb")):
        write(out, "gltf", os.path.basename(path), read(path))
    for path in glob.glob(os.path.join(scenes, "*.stage_config.json")):
        write(out, "stage_config", os.path.basename(path), read(path))


def pgm_crop(data, size):
    """The top-left size x size pixels of a binary PGM (P5, 8 bit), as a P5 file."""
    fields, pos = [], 0
    while len(fields) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.index(b"\n", pos)
            continue
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        fields.append(data[pos:end])
        pos = end
    width, height = int(fields[1]), int(fields[2])
    pixels = data[pos + 1:]
    rows = [pixels[y * width:y * width + size] for y in range(min(size, height))]
    return b"P5\n%d %d\n255\n" % (min(size, width), len(rows)) + b"".join(rows)


def floorplan_seeds(out, data):
    plans = os.path.join(data, "floorplans")
    for path in glob.glob(os.path.join(plans, "*.png")):
        write(out, "floorplan", os.path.basename(path), read(path))
    for path in glob.glob(os.path.join(plans, "*.pgm")):
        write(out, "floorplan", os.path.basename(path) + ".64.pgm", pgm_crop(read(path), 64))


def grid_seeds(out, data):
    movingai = os.path.join(data, "movingai")
    for path in glob.glob(os.path.join(movingai, "*.map")):
        write(out, "movingai_map", os.path.basename(path), read(path))
    for scen in glob.glob(os.path.join(movingai, "*.scen")):
        lines = read(scen).split(b"\n")
        header = lines[1].split(b"\t") if len(lines) > 1 else []
        map_name = os.path.basename(header[1].decode()) if len(header) > 1 else ""
        map_path = os.path.join(movingai, map_name)
        if not os.path.exists(map_path):
            continue
        text = b"\n".join(lines[:12]) + b"\n"
        write(out, "movingai_scen", os.path.basename(scen), read(map_path) + b"\f" + text)
    log = os.path.join(data, "lidar", "carmen", "intel-corrected.log.gz")
    if os.path.exists(log):
        lines = read(log).split(b"\n")
        for n in (5, 40):
            write(out, "carmen", "intel_%d.log" % n, b"\n".join(lines[:n]) + b"\n")


def house_seeds(out, houses):
    """Files `safevln gen houses` and `scene convert` wrote (PLY, OBJ, .navmesh,
    connectivity, semantics)."""
    for path in glob.glob(os.path.join(houses, "**", "*"), recursive=True):
        name = os.path.basename(path)
        reader = ("ply" if name.endswith(".ply") else
                  "obj" if name.endswith(".obj") else
                  "navmesh" if name.endswith(".navmesh") else
                  "semantics" if name.endswith(".semantic.json") else
                  "connectivity" if name.endswith("_connectivity.json") else None)
        if reader and os.path.isfile(path):
            write(out, reader, name, read(path))


def checkpoint_seeds(out, models):
    """Shipped checkpoints: whole (one per model kind) and cut after the JSON header, which
    keeps the container and config paths fast to fuzz."""
    seen = set()
    for path in sorted(glob.glob(os.path.join(models, "*", "*.ckpt"))):
        data = read(path)
        kind = data[:8]
        if len(data) < 16 or kind in seen:
            continue
        seen.add(kind)
        header_end = 16 + int.from_bytes(data[12:16], "little")
        name = os.path.basename(os.path.dirname(path)) + "_" + os.path.basename(path)
        write(out, "checkpoint", name, data)
        write(out, "checkpoint", name + ".header", data[:header_end + 64])


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--data", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--houses")
    p.add_argument("--models")
    a = p.parse_args()
    shutil.rmtree(a.out, ignore_errors=True)
    r2r_seeds(a.out, a.data)
    scene_seeds(a.out, a.data)
    floorplan_seeds(a.out, a.data)
    grid_seeds(a.out, a.data)
    if a.houses and os.path.isdir(a.houses):
        house_seeds(a.out, a.houses)
    if a.models and os.path.isdir(a.models):
        checkpoint_seeds(a.out, a.models)
    for reader in sorted(os.listdir(a.out)):
        files = os.listdir(os.path.join(a.out, reader))
        size = sum(os.path.getsize(os.path.join(a.out, reader, f)) for f in files)
        print("seeds %-14s %3d files %8d bytes" % (reader, len(files), size))


if __name__ == "__main__":
    main()
