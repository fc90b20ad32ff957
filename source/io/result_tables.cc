#include <perideal/io/result_tables.h>

namespace perideal
{
  namespace IO
  {
    void
    ProbeTable::open(const std::string  &directory,
                     const std::uint64_t continue_at)
    {
      file.open(directory + "/probes.csv",
                "time,probe,x,y,z,u_x,u_y,u_z,v_x,v_y,v_z,sigma_xx,sigma_yy,"
                "sigma_zz,sigma_xy,sigma_xz,sigma_yz,E_xx,E_yy,E_zz,E_xy,E_xz,"
                "E_yz,von_mises,damage",
                continue_at);
    }



    void
    ProbeTable::write(const double                        time,
                      const unsigned int                  probe,
                      const TimeIntegration::ProbeSample &s)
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
    StatisticsTable::open(const std::string              &directory,
                          const std::vector<std::string> &region_names,
                          const bool                      with_overlap,
                          const std::uint64_t             continue_at)
    {
      overlap_column = with_overlap;
      std::string header =
        "step,time,dt,kinetic_energy,strain_energy,external_work,"
        "total_energy,max_velocity,broken_bonds,damaged_nodes,"
        "wall_time,fragments";
      n_region_columns = region_names.size() > 1 ? region_names.size() : 0;
      if (n_region_columns > 0)
        for (const std::string &name : region_names)
          header += "," + name + "_kinetic_energy," + name + "_strain_energy";
      if (overlap_column)
        header += ",overlap_critical_bonds";
      file.open(directory + "/statistics.csv", header, continue_at);
    }



    void
    StatisticsTable::write(const StatisticsRow &r)
    {
      std::vector<double> values = {static_cast<double>(r.step),
                                    r.time,
                                    r.time_step,
                                    r.kinetic_energy,
                                    r.strain_energy,
                                    r.external_work,
                                    r.kinetic_energy + r.strain_energy -
                                      r.external_work,
                                    r.max_velocity,
                                    static_cast<double>(r.broken_bonds),
                                    static_cast<double>(r.damaged_nodes),
                                    r.wall_time,
                                    static_cast<double>(r.fragments)};
      for (unsigned int k = 0; k < n_region_columns; ++k)
        {
          values.push_back(r.regions[k].kinetic_energy);
          values.push_back(r.regions[k].strain_energy);
        }
      if (overlap_column)
        values.push_back(static_cast<double>(r.overlap_critical_bonds));
      file.write_row(values);
    }
  } // namespace IO
} // namespace perideal
