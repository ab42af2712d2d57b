- type: a.frames
- type: b.cloud
  size: 0.01
- type: c.pose
  flag: true
  name: y
