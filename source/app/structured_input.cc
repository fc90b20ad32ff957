#include <perideal/app/application.h>
#include <perideal/app/structured_input.h>
#include <perideal/base/parameter_tools.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>

#include <cctype>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace perideal
{
  namespace App
  {
    namespace
    {
      using Tree = boost::property_tree::ptree;

      /** A name of deal.II's XML format as written: every character but
       * [a-zA-Z0-9] is stored as '_' and two hexadecimal digits. */
      std::string
      demangle(const std::string &name)
      {
        std::string text;
        for (std::size_t i = 0; i < name.size(); ++i)
          if (name[i] == '_' && i + 2 < name.size() &&
              std::isxdigit(static_cast<unsigned char>(name[i + 1])) &&
              std::isxdigit(static_cast<unsigned char>(name[i + 2])))
            {
              text += static_cast<char>(
                std::stoi(name.substr(i + 1, 2), nullptr, 16));
              i += 2;
            }
          else
            text += name[i];
        return text;
      }

      /**
       * The first entry of @p tree (below the subsection @p path of
       * @p prm, entered) that @p prm refuses, as a message naming it by
       * its path; empty if it takes them all. An entry is a leaf, or a
       * node with a "value" child (the form deal.II prints); any other
       * node is a subsection.
       */
      std::string
      first_refused_entry(dealii::ParameterHandler &prm,
                          const Tree               &tree,
                          const std::string        &path,
                          const bool                mangled)
      {
        for (const auto &[stored, child] : tree)
          {
            if (stored == "<xmlattr>" || stored == "<xmlcomment>")
              continue;
            const std::string key   = mangled ? demangle(stored) : stored;
            const std::string name  = path.empty() ? key : path + "/" + key;
            const auto        value = child.get_child_optional("value");
            if (child.empty() || value)
              {
                const std::string text = value ? value->data() : child.data();
                try
                  {
                    prm.set(key, text);
                  }
                catch (const dealii::ParameterHandler::ExcEntryUndeclared &)
                  {
                    return "'" + name +
                           "' is not a declared entry (perideal "
                           "--print-parameters lists them all)";
                  }
                catch (const dealii::ExceptionBase &e)
                  {
                    return "parameter '" + name + "' = '" + text +
                           "': " + Base::exception_text(e);
                  }
              }
            else
              {
                prm.enter_subsection(key);
                const std::string refused =
                  first_refused_entry(prm, child, name, mangled);
                prm.leave_subsection();
                if (!refused.empty())
                  return refused;
              }
          }
        return "";
      }

      /** The file's tree as deal.II reads it: XML below its root. */
      Tree
      read_tree(const std::string &filename, const bool xml)
      {
        Tree tree;
        if (xml)
          {
            boost::property_tree::read_xml(filename, tree);
            for (const auto &[name, root] : tree)
              if (name != "<xmlcomment>")
                return root;
            return Tree();
          }
        boost::property_tree::read_json(filename, tree);
        return tree;
      }
    } // namespace



    void
    read_structured_parameter_file(dealii::ParameterHandler &prm,
                                   const std::string        &filename)
    {
      const bool xml = std::filesystem::path(filename).extension() == ".xml";
      const std::string where = "in the parameter file '" + filename + "'";
      std::string       reason;
      try
        {
          prm.parse_input(filename);
          return;
        }
      catch (const boost::property_tree::file_parser_error &e)
        {
          throw std::runtime_error(
            where + ", line " + std::to_string(e.line()) + ": " + e.message());
        }
      catch (const dealii::ExceptionBase &e)
        {
          reason = Base::exception_text(e);
        }

      // Which entry: each one set on a handler of its own, in the file's
      // order, until one is refused.
      std::string refused;
      try
        {
          dealii::ParameterHandler check;
          declare_all_parameters(check);
          refused =
            first_refused_entry(check, read_tree(filename, xml), "", xml);
        }
      catch (const boost::property_tree::file_parser_error &e)
        {
          throw std::runtime_error(
            where + ", line " + std::to_string(e.line()) + ": " + e.message());
        }
      catch (const std::exception &)
        {
          // Not a refusal of an entry: deal.II's reason stands.
        }
      throw std::runtime_error(where + ": " +
                               (refused.empty() ? reason : refused));
    }
  } // namespace App
} // namespace perideal
