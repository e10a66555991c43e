#Detections linked into tracks, and tracks of two detector runs matched(docs / detection.md).
target_sources(tessera_core PRIVATE hungarian.cc track_inheritance.cc track_linker.cc)
    target_link_libraries(tessera_core PRIVATE opencv_video)
