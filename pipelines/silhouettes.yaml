# Load the dataset's silhouettes and dump them as PNG (a quick look at the input).
- type: silhouette.load
  dump: true
