# One library per stage or concern; each folder has include/voxcap/<module>/ and src/.
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(plot)
add_subdirectory(eval)
add_subdirectory(pipeline)
add_subdirectory(silhouette)
add_subdirectory(carving)
add_subdirectory(voxel_classes)
