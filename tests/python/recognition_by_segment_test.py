#!/usr/bin/env python3
"""scripts/recognition_by_segment.py on a hand-made evaluation: each image's top estimate goes to the
right class, by the analytic projection of its origin."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts",
                      "recognition_by_segment.py")
GT_HEADER = "scene_id,im_id,gt_id,obj_id,visib_fract,cam_from_obj_R,cam_from_obj_t,fx,fy,cx,cy\n"
EST_HEADER = "method,est_id,scene_id,im_id,obj_id,score,R,t,time_s\n"
R = "1 0 0 0 1 0 0 0 1"


class RecognitionBySegment(unittest.TestCase):
    def test_each_image_goes_to_its_class(self):
        with tempfile.TemporaryDirectory() as root:
            with open(f"{root}/models_info.json", "w", encoding="utf-8") as f:
                json.dump({"1": {"diameter": 100.0}, "2": {"diameter": 100.0}}, f)  # mm
            # Every object 1 m ahead: one diameter is 500 px * 0.1 m / 1 m = 50 px in the image.
            gt = [f"1,{i},0,1,1,{R},0 0 1,500,500,320,240\n" for i in range(4)]
            gt.append(f"1,4,0,1,1,{R},0 0 1,500,500,320,240\n")
            gt.append(f"1,4,1,2,1,{R},0.2 0 1,500,500,320,240\n")  # two objects: skipped
            with open(f"{root}/gt.csv", "w", encoding="utf-8") as f:
                f.write(GT_HEADER + "".join(gt))
            est = [
                # image 0: the right model on the object, a weaker wrong one elsewhere
                f"m,0,1,0,1,0.9,{R},0.01 0 1,0\n", f"m,1,1,0,2,0.5,{R},0.5 0 1,0\n",
                # image 1: a wrong model 0.09 m aside at 1 m: 45 px, within the 50 px
                f"m,0,1,1,2,0.9,{R},0.09 0 1,0\n",
                # image 2: the right model, but 0.11 m aside (55 px): another segment
                f"m,0,1,2,1,0.9,{R},0.11 0 1,0\n",
                # image 3: no estimate; image 4: two objects
                f"m,0,1,4,1,0.9,{R},0 0 1,0\n",
            ]
            with open(f"{root}/estimates.csv", "w", encoding="utf-8") as f:
                f.write(EST_HEADER + "".join(est))
            out = subprocess.run([sys.executable, SCRIPT, root, root], capture_output=True, text=True)
            self.assertEqual(out.returncode, 0, out.stderr)
            rows = [line for line in out.stdout.splitlines() if line.startswith("| m |")]
            self.assertEqual(rows, ["| m | 1 | 4 | 1 | 1 | 1 | 1 |"])


if __name__ == "__main__":
    unittest.main()
