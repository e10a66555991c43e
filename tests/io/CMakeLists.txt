add_subdirectory(db)
add_subdirectory(readers)
add_subdirectory(pcl)
add_subdirectory(synth)
