#ifndef perideal_pd_lattice_nodes_h
#define perideal_pd_lattice_nodes_h

#include <perideal/geometry/scene.h>
#include <perideal/pd/node_set.h>

#include <cstdint>
#include <functional>
#include <vector>

namespace perideal
{
  namespace PD
  {
    /**
     * Whether create_lattice_nodes() can build the nodes of @p scene: a
     * box without global refinement, whose cells form a regular lattice.
     */
    bool
    is_lattice_scene(const Geometry::Scene &scene);

    /**
     * Centre, volume and zone of every active cell of @p scene's mesh, as
     * Scene::create_triangulation() numbers them: for a lattice scene
     * computed from the lattice without building the mesh (same bits;
     * the notches' cells left out, the others in lexicographic order), for
     * any other from the mesh.
     */
    CellGeometry
    scene_cells(const Geometry::Scene &scene);

    /**
     * The cells of scene_cells() whose centre passes @p keep, in the same
     * order, with the index of each among all cells (its global identity)
     * in @p index. A lattice scene holds nothing of the cells it leaves
     * out: a coupled scene keeps only those of its peridynamic part.
     */
    CellGeometry
    scene_cells(const Geometry::Scene                               &scene,
                const std::function<bool(const dealii::Point<3> &)> &keep,
                std::vector<std::uint64_t>                          &index);

    /**
     * The nodes of process @p rank out of @p n_ranks for a lattice scene,
     * without building the mesh or the node list of the whole body: the
     * same NodeSet as distribute_nodes(create_nodes(tria), rank, n_ranks,
     * horizon) with the scene's triangulation (same Morton positions,
     * global identities, blocks and ghosts; centres and volumes from the
     * same vertices), at the cost of a few bytes per lattice cell on each
     * process (its Morton code while the positions are counted) instead of
     * a mesh and a node list of the whole body.
     *
     * Owned nodes follow from the Morton blocks; ghosts are the lattice
     * cells within @p horizon of an owned node that another process owns,
     * found through the lattice offsets within the horizon, which
     * @p horizon_of_spacing gives for the lattice spacing.
     */
    NodeSet
    create_lattice_nodes(
      const Geometry::Scene               &scene,
      const unsigned int                   rank,
      const unsigned int                   n_ranks,
      const std::function<double(double)> &horizon_of_spacing);
  } // namespace PD
} // namespace perideal

#endif
