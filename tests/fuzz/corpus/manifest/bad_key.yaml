takes:
  - datset: a
