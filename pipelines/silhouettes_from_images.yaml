# Silhouettes extracted from the dataset's colour frames, dumped as PNG (to tune silhouette.extract).
- type: silhouette.extract
  consistency: true
  dump: true
