/* ----------------------------------------------------------------------
   concrete-dem as a LAMMPS plugin: "plugin load concreteplugin.so" registers the package's
   styles in a PLUGIN-enabled LAMMPS of the same version.
------------------------------------------------------------------------- */

#include "lammpsplugin.h"

#include "fix_concrete_links.h"
#include "pair_concrete.h"
#include "version.h"

using namespace LAMMPS_NS;

static Pair *concrete_creator(LAMMPS *lmp)
{
  return new PairConcrete(lmp);
}

static Fix *concrete_links_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixConcreteLinks(lmp, argc, argv);
}

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  auto register_plugin = (lammpsplugin_regfunc) regfunc;
  lammpsplugin_t plugin;

  plugin.version = LAMMPS_VERSION;
  plugin.author = "concrete-dem developers";
  plugin.handle = handle;

  plugin.style = "pair";
  plugin.name = "concrete";
  plugin.info = "concrete-dem: cohesive links and contacts (Hentz et al. 2004)";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &concrete_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "CONCRETE_LINKS";
  plugin.info = "concrete-dem: link store of pair style concrete (internal)";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &concrete_links_creator;
  (*register_plugin)(&plugin, lmp);
}
