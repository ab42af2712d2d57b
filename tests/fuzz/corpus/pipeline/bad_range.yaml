- type: b.cloud
  size: -1
