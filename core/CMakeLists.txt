# One folder and one target per concept; core/ never depends on gRPC or generated protos.
add_subdirectory(common)
add_subdirectory(ik)
add_subdirectory(robot)
add_subdirectory(scene)
add_subdirectory(collision)
add_subdirectory(synergy)
add_subdirectory(demo)
add_subdirectory(mapping)
