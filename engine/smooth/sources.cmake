# Further sources of the smooth module (the linear-system smoothers); paths relative to engine/.
target_sources(evenmesh_engine PRIVATE
  smooth/linear.cpp
)
