# PCL stays private and in the pcl_*.cpp files (slow headers); public headers
# are plain Eigen/std. We link PCL's library files, not its imported targets:
# those carry VTK's link interface (VTK::mpi -> MPI::MPI_C, not found on
# Debian 12 without MPI), which fails CMake's generate step, and none of the
# parts we use needs VTK.
set(APLOOP_GEOMETRY_PCL ${PCL_COMMON_LIBRARY} ${PCL_IO_LIBRARY} ${PCL_SAMPLE_CONSENSUS_LIBRARY}
    ${PCL_SEGMENTATION_LIBRARY} ${PCL_SEARCH_LIBRARY} ${PCL_KDTREE_LIBRARY}
    ${PCL_OCTREE_LIBRARY} ${PCL_FEATURES_LIBRARY} ${PCL_FILTERS_LIBRARY})
aploop_module(geometry
  SOURCES pcl_cloud_io.cpp pcd_header.cpp pcl_plane.cpp pcl_segmentation.cpp labels.cpp depth_view.cpp
          voxels.cpp point_index.cpp observation.cpp sem_extraction.cpp kmeans.cpp
          access_cone.cpp access_thesis.cpp access_free_space.cpp perception.cpp
          pictures.cpp
  TESTS cloud_io_test.cpp geometry_test.cpp point_index_test.cpp voxels_test.cpp
  # The known-geometry scenes take 2-10 s each under ASan: one entry per test
  # so that a parallel ctest spreads them (as one suite they ran 79 s, last
  # and alone, in a fresh CI run).
  ALONE "^Geometry\\."
  DEPS aploop::core aploop::sim aploop::sec Eigen3::Eigen
  PRIVATE_DEPS nlohmann_json::nlohmann_json OpenCV::imgproc ${APLOOP_GEOMETRY_PCL})
target_include_directories(aploop_geometry SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
