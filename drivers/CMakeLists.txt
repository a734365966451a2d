# Interfaces to hardware or files (header-only for now; hardware implementations arrive with the
# onboard work of the roadmap).
add_library(swiftlet_drivers INTERFACE)
target_link_libraries(swiftlet_drivers INTERFACE swiftlet_core_msg)
