# Silhouettes extracted from the dataset's colour frames, dumped as PNG (to tune silhouette.extract).
- type: silhouette.extract
  consistency: true
  # A shadow lies on a surface: a doubted pixel whose ray meets the floor where the other cameras
  # see shadow stays a shadow; and, against background.png, the clean-up closes before it opens,
  # joining the fragments a shirt of the room's colour leaves (docs/method.md, "A shirt of the
  # wall's colour").
  consistency_floor_shadows: true
  close_first: true
  # consistency_components stays off here: it lowers the masks' IoU a little on both halves, for
  # the tracking's sake (track_from_images.yaml; docs/method.md, "Components the other views keep").
  dump: true
