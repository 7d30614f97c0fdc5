#include "meshfit/export/write_cad.h"

#include <array>
#include <fstream>
#include <functional>
#include <sstream>

#include <APIHeaderSection_MakeHeader.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Writer.hxx>
#include <IGESData_GlobalSection.hxx>
#include <IGESData_IGESModel.hxx>
#include <Interface_Static.hxx>
#include <STEPControl_Controller.hxx>
#include <STEPControl_Writer.hxx>
#include <StepBasic_Product.hxx>
#include <StepData_StepModel.hxx>
#include <TCollection_HAsciiString.hxx>

#include "meshfit/core/atomic_file.h"
#include "meshfit/core/error.h"
#include "meshfit/export/detail/occt_shape.h"

namespace meshfit {
namespace {

struct UnitNames {
  LengthUnit unit;
  const char* name;  // ours
  const char* step;  // write.step.unit / xstep.cascade.unit
  const char* iges;  // IGES global section unit name
  double in_mm;
};

constexpr std::array<UnitNames, 5> units = {{
    {LengthUnit::mm, "mm", "MM", "MM", 1.0},
    {LengthUnit::cm, "cm", "CM", "CM", 10.0},
    {LengthUnit::m, "m", "M", "M", 1000.0},
    {LengthUnit::inch, "in", "INCH", "IN", 25.4},
    {LengthUnit::foot, "ft", "FT", "FT", 304.8},
}};

const UnitNames& names(LengthUnit unit) {
  for (const UnitNames& u : units)
    if (u.unit == unit) return u;
  throw InternalError("unknown length unit");
}

//! Runs `translate(tmp)` under the data exchange lock, with `tmp` a temporary file beside `path`
//! renamed to `path` when done. The temporary file is created first so that an unwritable place
//! gives a clear error before the translator runs.
void translate_to(const std::filesystem::path& path, const std::function<void(const std::filesystem::path&)>& translate) {
  detail::silence_occt();
  write_path_atomically(path, [&](const std::filesystem::path& tmp) {
    if (!std::ofstream(tmp, std::ios::binary | std::ios::trunc)) throw IoError(path.string() + ": cannot create the file");
    const std::lock_guard lock(detail::data_exchange_mutex());
    translate(tmp);
  });
}

}  // namespace

LengthUnit parse_length_unit(std::string_view name) {
  for (const UnitNames& u : units)
    if (name == u.name) return u.unit;
  std::ostringstream m;
  m << "unknown length unit '" << name << "' (use";
  for (const UnitNames& u : units) m << ' ' << u.name;
  m << ')';
  throw InvalidInputError(m.str());
}

const char* length_unit_name(LengthUnit unit) { return names(unit).name; }

const char* generator_name() { return "meshfit " MESHFIT_VERSION; }

const char* detail::step_unit_name(LengthUnit unit) { return names(unit).step; }

void write_step(const std::filesystem::path& path, const BrepShape& shape, const CadWriteOptions& options) {
  translate_to(path, [&](const std::filesystem::path& tmp) {
    STEPControl_Controller::Init();
    const char* unit = detail::step_unit_name(options.units);
    Interface_Static::SetCVal("xstep.cascade.unit", unit);
    Interface_Static::SetCVal("write.step.unit", unit);
    Interface_Static::SetCVal("write.step.schema", "AP214IS");
    Interface_Static::SetCVal("write.step.product.name", options.product_name.c_str());
    STEPControl_Writer writer;
    if (writer.Transfer(shape.impl().shape, STEPControl_AsIs) != IFSelect_RetDone)
      throw InternalError(path.string() + ": the STEP translator refused the shape");
    // The translator names the product "NAME 1": give it the name as asked.
    const Handle(StepData_StepModel)& model = writer.Model();
    const Handle(TCollection_HAsciiString) product = new TCollection_HAsciiString(options.product_name.c_str());
    for (int i = 1; i <= model->NbEntities(); ++i)
      if (const Handle(StepBasic_Product) p = Handle(StepBasic_Product)::DownCast(model->Value(i)); !p.IsNull()) {
        p->SetId(product);
        p->SetName(product);
      }
    APIHeaderSection_MakeHeader header(model);
    header.SetDescriptionValue(1, new TCollection_HAsciiString("meshfit B-spline patch network"));
    header.SetName(new TCollection_HAsciiString(path.filename().string().c_str()));
    header.SetOriginatingSystem(new TCollection_HAsciiString(generator_name()));
    if (writer.Write(tmp.string().c_str()) != IFSelect_RetDone) throw IoError(path.string() + ": writing the STEP file failed");
  });
}

void write_iges(const std::filesystem::path& path, const BrepShape& shape, const CadWriteOptions& options) {
  translate_to(path, [&](const std::filesystem::path& tmp) {
    IGESControl_Controller::Init();
    Interface_Static::SetCVal("xstep.cascade.unit", detail::step_unit_name(options.units));
    // B-rep mode (1): the shape's topology as IGES 5.3 B-rep entities (manifold solid 186, shell
    // 514, face 510, loop 508, edge and vertex lists 504 / 502), each edge written once and shared
    // by its faces, so a closed network reads back as a closed shell without free edges. Face
    // mode (0) would write every face as a trimmed surface on its own, each with its own copy of
    // its edges.
    IGESControl_Writer writer(names(options.units).iges, 1);
    {
      // The writer scales from the model's "cascade unit" to the file's: the same, so the
      // geometry is written as is.
      IGESData_GlobalSection global = writer.Model()->GlobalSection();
      global.SetCascadeUnit(names(options.units).in_mm);
      writer.Model()->SetGlobalSection(global);
    }
    if (!writer.AddShape(shape.impl().shape)) throw InternalError(path.string() + ": the IGES translator refused the shape");
    writer.ComputeModel();
    IGESData_GlobalSection global = writer.Model()->GlobalSection();
    global.SetSystemId(new TCollection_HAsciiString(generator_name()));
    global.SetSendName(new TCollection_HAsciiString(options.product_name.c_str()));
    global.SetReceiveName(new TCollection_HAsciiString(options.product_name.c_str()));
    global.SetFileName(new TCollection_HAsciiString(path.filename().string().c_str()));
    writer.Model()->SetGlobalSection(global);
    if (!writer.Write(tmp.string().c_str())) throw IoError(path.string() + ": writing the IGES file failed");
  });
}

}  // namespace meshfit
