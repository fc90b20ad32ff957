#include <perideal/io/application.h>

int
main(int argc, char **argv)
{
  return perideal::IO::main(argc, argv);
}
