pipeline: p.yaml
takes:
  - {dataset: a, name: x}
  - {dataset: b, name: x}
