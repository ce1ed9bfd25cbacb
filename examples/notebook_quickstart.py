# Render a scene, show it, and read the depth: paste into a notebook (`pip install ./clients/python`).
import json, sys
import tpps
client = tpps.Client()  # the local tpps binary; tpps.Client("http://127.0.0.1:8080") for the service
img = client.render(json.load(open("examples/cylinder-sector.json")), width=320, height=240)
img.save(sys.argv[1] if len(sys.argv) > 1 else "quickstart.png")  # in a notebook: just `img`
depth = img.depth  # (240, 320) float32, +inf where no solid
print("hit pixels:", int((depth < float("inf")).sum()), "nearest:", float(depth.min()))
