#include "tools/cli/app.h"

int main(int argc, char** argv) { return evenmesh::cli::run_cli(argc, argv); }
