find_package(benchmark CONFIG REQUIRED)
