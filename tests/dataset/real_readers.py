#!/usr/bin/env python3
"""Reads an ldy dataset with the real readers Debian 12 ships, and scores the
exact ground truth as COCO detections.

  real_readers.py voc DATASET          torchvision 0.14's VOCDetection, every main set
  real_readers.py coco-ap COCO_DIR DATASET
      COCO_DIR is an `ldy convert --to coco` folder. Loads annotations/instances_all.json
      with the COCO API's indexing rules (pycocotools COCO.createIndex: Debian has no
      pycocotools, so torchvision's CocoDetection cannot be imported), opens every image
      as CocoDetection would (root = COCO_DIR/images), then scores the exact boxes of
      DATASET/groundtruth.jsonl as detections with the COCO evaluator's bbox rules
      (COCOeval: IoU 0.50:0.95, 101 recall points, maxDets 100, area 'all').

Prints one JSON object; exits 1 with a message on the first disagreement."""
import json
import os
import sys
import tempfile
import xml.etree.ElementTree as ET

import numpy as np


def fail(message):
    print(message, file=sys.stderr)
    sys.exit(1)


def read_voc_boxes(path):
    root = ET.parse(path).getroot()
    size = root.find("size")
    boxes = []
    for obj in root.iter("object"):
        b = obj.find("bndbox")
        boxes.append([int(b.findtext(k)) for k in ("xmin", "ymin", "xmax", "ymax")])
    return int(size.findtext("width")), int(size.findtext("height")), boxes


def check_voc(dataset):
    from torchvision.datasets import VOCDetection

    counts = {}
    with tempfile.TemporaryDirectory() as root:
        os.makedirs(os.path.join(root, "VOCdevkit"))
        os.symlink(os.path.abspath(dataset), os.path.join(root, "VOCdevkit", "VOC2012"))
        for image_set in ("train", "val", "trainval"):
            ds = VOCDetection(root, year="2012", image_set=image_set, download=False)
            listed = [l.split()[0] for l in open(os.path.join(dataset, "ImageSets", "Main", image_set + ".txt")) if l.strip()]
            if len(ds) != len(listed):
                fail(f"VOCDetection({image_set}) has {len(ds)} images, the list {len(listed)}")
            for i in range(len(ds)):
                image, target = ds[i]
                width, height, boxes = read_voc_boxes(os.path.join(dataset, "Annotations", listed[i] + ".xml"))
                if image.size != (width, height):
                    fail(f"{listed[i]}: VOCDetection's image is {image.size}, the annotation says {(width, height)}")
                objects = target["annotation"].get("object", [])
                got = [[int(o["bndbox"][k]) for k in ("xmin", "ymin", "xmax", "ymax")] for o in objects]
                if got != boxes:
                    fail(f"{listed[i]}: VOCDetection's boxes {got} differ from the file's {boxes}")
            counts[image_set] = len(ds)
    return {"reader": "torchvision.datasets.VOCDetection", "images": counts}


class CocoIndex:
    """pycocotools COCO.createIndex's rules: ids index images, annotations and
    categories; annotations are grouped by image_id."""

    def __init__(self, path):
        self.dataset = json.load(open(path))
        self.anns, self.imgs, self.cats, self.img_to_anns = {}, {}, {}, {}
        for img in self.dataset["images"]:
            if img["id"] in self.imgs:
                fail(f"{path}: image id {img['id']} twice")
            self.imgs[img["id"]] = img
            self.img_to_anns[img["id"]] = []
        for cat in self.dataset["categories"]:
            self.cats[cat["id"]] = cat
        for ann in self.dataset["annotations"]:
            if ann["id"] in self.anns:
                fail(f"{path}: annotation id {ann['id']} twice")
            if ann["image_id"] not in self.imgs:
                fail(f"{path}: annotation {ann['id']} names image {ann['image_id']}, which is not listed")
            for key in ("bbox", "area", "iscrowd", "segmentation", "category_id"):
                if key not in ann:
                    fail(f"{path}: annotation {ann['id']} has no '{key}'")
            self.anns[ann["id"]] = ann
            self.img_to_anns[ann["image_id"]].append(ann)


def box_iou(d, g, crowd):
    dx1, dy1, dx2, dy2 = d[0], d[1], d[0] + d[2], d[1] + d[3]
    gx1, gy1, gx2, gy2 = g[0], g[1], g[0] + g[2], g[1] + g[3]
    iw = max(0.0, min(dx2, gx2) - max(dx1, gx1))
    ih = max(0.0, min(dy2, gy2) - max(dy1, gy1))
    inter = iw * ih
    union = d[2] * d[3] if crowd else d[2] * d[3] + g[2] * g[3] - inter
    return inter / union if union > 0 else 0.0


def coco_ap(index, detections, max_dets=100):
    """COCOeval.evaluate + accumulate for iouType 'bbox', areaRng 'all'."""
    iou_thrs = np.linspace(0.5, 0.95, 10)
    rec_thrs = np.linspace(0.0, 1.0, 101)
    precision = -np.ones((len(iou_thrs), len(rec_thrs), len(index.cats)))
    for k, cat in enumerate(sorted(index.cats)):
        scores, matched, ignored, n_gt = [], [], [], 0
        for img in sorted(index.imgs):
            gts = [a for a in index.img_to_anns[img] if a["category_id"] == cat]
            dts = [d for d in detections if d["image_id"] == img and d["category_id"] == cat]
            gt_ignore = np.array([1 if a["iscrowd"] else 0 for a in gts])
            order = np.argsort(gt_ignore, kind="mergesort")
            gts = [gts[i] for i in order]
            gt_ignore = gt_ignore[order]
            dts = sorted(dts, key=lambda d: -d["score"])[:max_dets]
            n_gt += int((gt_ignore == 0).sum())
            gt_matched = np.zeros((len(iou_thrs), len(gts)))
            dt_matched = np.zeros((len(iou_thrs), len(dts)))
            dt_ignore = np.zeros((len(iou_thrs), len(dts)))
            for t, thr in enumerate(iou_thrs):
                for di, d in enumerate(dts):
                    best, m = min(thr, 1 - 1e-10), -1
                    for gi, g in enumerate(gts):
                        if gt_matched[t, gi] > 0 and not g["iscrowd"]:
                            continue
                        if m > -1 and gt_ignore[m] == 0 and gt_ignore[gi] == 1:
                            break
                        iou = box_iou(d["bbox"], g["bbox"], g["iscrowd"])
                        if iou < best:
                            continue
                        best, m = iou, gi
                    if m == -1:
                        continue
                    dt_ignore[t, di] = gt_ignore[m]
                    dt_matched[t, di] = 1
                    gt_matched[t, m] = 1
            scores += [d["score"] for d in dts]
            matched.append(dt_matched)
            ignored.append(dt_ignore)
        if n_gt == 0 or not scores:
            continue
        order = np.argsort(-np.array(scores), kind="mergesort")
        dtm = np.concatenate(matched, axis=1)[:, order]
        dti = np.concatenate(ignored, axis=1)[:, order]
        tps = np.logical_and(dtm, np.logical_not(dti))
        fps = np.logical_and(np.logical_not(dtm), np.logical_not(dti))
        for t in range(len(iou_thrs)):
            tp = np.cumsum(tps[t]).astype(float)
            fp = np.cumsum(fps[t]).astype(float)
            rc = tp / n_gt
            pr = (tp / (fp + tp + np.spacing(1))).tolist()
            for i in range(len(pr) - 1, 0, -1):
                pr[i - 1] = max(pr[i - 1], pr[i])
            q = np.zeros(len(rec_thrs))
            inds = np.searchsorted(rc, rec_thrs, side="left")
            for ri, pi in enumerate(inds):
                if pi < len(pr):
                    q[ri] = pr[pi]
            precision[t, :, k] = q
    valid = precision[precision > -1]
    return float(valid.mean()) if valid.size else -1.0


def check_coco(coco_dir, dataset):
    from PIL import Image

    path = os.path.join(coco_dir, "annotations", "instances_all.json")
    index = CocoIndex(path)
    for img in index.imgs.values():  # CocoDetection._load_image
        with Image.open(os.path.join(coco_dir, "images", img["file_name"])) as image:
            if image.size != (img["width"], img["height"]):
                fail(f"{img['file_name']}: image is {image.size}, the file says {(img['width'], img['height'])}")
    id_of = {img["file_name"]: img["id"] for img in index.imgs.values()}
    detections, scene_of = [], {}
    for line in open(os.path.join(dataset, "groundtruth.jsonl")):
        if not line.strip():
            continue
        r = json.loads(line)
        image_id = id_of[os.path.basename(r["image"])]
        scene_of[image_id] = r.get("conditions", {}).get("scene", "?")
        b = r.get("bbox_px")
        if b is None or r.get("visible_fraction", 0) <= 0:
            continue
        # docs/ground_truth.md: pixel centres at integers; COCO: the image's corner at 0.
        detections.append({"image_id": image_id, "category_id": 1, "score": 1.0,
                           "bbox": [b[0] + 0.5, b[1] + 0.5, b[2] - b[0], b[3] - b[1]]})
    result = {"reader": "COCO API rules (createIndex, COCOeval bbox)", "images": len(index.imgs),
              "annotations": len(index.anns), "ap": round(coco_ap(index, detections), 6), "ap_by_scene": {}}
    for scene in sorted(set(scene_of.values())):
        sub = CocoIndex.__new__(CocoIndex)
        sub.cats = index.cats
        sub.imgs = {i: im for i, im in index.imgs.items() if scene_of.get(i) == scene}
        sub.img_to_anns = {i: index.img_to_anns[i] for i in sub.imgs}
        dets = [d for d in detections if d["image_id"] in sub.imgs]
        result["ap_by_scene"][scene] = round(coco_ap(sub, dets), 6)
    return result


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "voc":
        print(json.dumps(check_voc(sys.argv[2])))
    elif len(sys.argv) == 4 and sys.argv[1] == "coco-ap":
        print(json.dumps(check_coco(sys.argv[2], sys.argv[3])))
    else:
        fail(__doc__)
