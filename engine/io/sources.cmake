# Sources of the io module (included from engine/CMakeLists.txt; paths relative to engine/).
target_sources(evenmesh_engine PRIVATE
)
