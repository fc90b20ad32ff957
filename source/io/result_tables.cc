#include <perideal/io/result_tables.h>

namespace perideal
{
  namespace IO
  {
    void
    ProbeTable::open(const std::string &directory)
    {
      file.open(directory + "/probes.csv",
                "time,probe,x,y,z,u_x,u_y,u_z,v_x,v_y,v_z,sigma_xx,sigma_yy,"
                "sigma_zz,sigma_xy,sigma_xz,sigma_yz,E_xx,E_yy,E_zz,E_xy,E_xz,"
                "E_yz,von_mises,damage");
    }



    void
    ProbeTable::write(const double       time,
                      const unsigned int probe,
                      const ProbeSample &s)
    {
      const auto &S = s.stress;
      const auto &E = s.strain;
      file.write_row({time,
                      static_cast<double>(probe),
                      s.position[0],
                      s.position[1],
                      s.position[2],
                      s.displacement[0],
                      s.displacement[1],
                      s.displacement[2],
                      s.velocity[0],
                      s.velocity[1],
                      s.velocity[2],
                      S[0][0],
                      S[1][1],
                      S[2][2],
                      S[0][1],
                      S[0][2],
                      S[1][2],
                      E[0][0],
                      E[1][1],
                      E[2][2],
                      E[0][1],
                      E[0][2],
                      E[1][2],
                      s.von_mises,
                      s.damage});
    }



    void
    StatisticsTable::open(const std::string &directory)
    {
      file.open(directory + "/statistics.csv",
                "step,time,dt,kinetic_energy,strain_energy,external_work,"
                "total_energy,max_velocity,broken_bonds,damaged_nodes,"
                "wall_time,fragments");
    }



    void
    StatisticsTable::write(const StatisticsRow &r)
    {
      file.write_row({static_cast<double>(r.step),
                      r.time,
                      r.time_step,
                      r.kinetic_energy,
                      r.strain_energy,
                      r.external_work,
                      r.kinetic_energy + r.strain_energy - r.external_work,
                      r.max_velocity,
                      static_cast<double>(r.broken_bonds),
                      static_cast<double>(r.damaged_nodes),
                      r.wall_time,
                      static_cast<double>(r.fragments)});
    }
  } // namespace IO
} // namespace perideal

#include <perideal/io/parameter_tools.h>

#include <deal.II/base/utilities.h>

namespace perideal
{
  namespace IO
  {
    void
    declare_probe_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Probes");
      prm.declare_entry("Points",
                        "",
                        dealii::Patterns::Anything(),
                        "Probe points 'x,y,z; x,y,z; ...' [m]. A peridynamic "
                        "probe reports the node nearest to the point (which "
                        "must lie within one spacing of a node); probes.csv "
                        "gives that node's reference position.");
      prm.leave_subsection();
    }



    std::vector<dealii::Point<3>>
    parse_probe_points(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Probes");
      std::vector<dealii::Point<3>> points;
      for (const std::string &p :
           dealii::Utilities::split_string_list(prm.get("Points"), ';'))
        if (!p.empty())
          points.push_back(parse_point(p, "Probes/Points"));
      prm.leave_subsection();
      return points;
    }
  } // namespace IO
} // namespace perideal
