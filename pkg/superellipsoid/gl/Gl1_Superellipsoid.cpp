#include "Gl1_Superellipsoid.hpp"
#define GL_GLEXT_PROTOTYPES // buffer objects (OpenGL 1.5), exported by Mesa's libGL
#include <lib/opengl/OpenGLWrapper.hpp>
#include <GL/glext.h>
#include <GL/glx.h>
#include <superellipsoid/math/SurfaceMesh.hpp>

#include <algorithm>
#include <iostream>
#include <map>
#include <mutex>
#include <tuple>

namespace yade {

YADE_PLUGIN((Gl1_Superellipsoid));

int  Gl1_Superellipsoid::quality = 6;
bool Gl1_Superellipsoid::wire    = false;

namespace {

	// Half-lengths along +x, +y, +z and -x, -y, -z (0: as the + side), the indices and the subdivisions.
	using MeshKey = std::tuple<double, double, double, double, double, double, double, double, int>;

	// A mesh in the driver's memory: interleaved float positions and normals, and triangle indices.
	struct GpuMesh {
		GLuint  vertices { 0 }, indices { 0 };
		GLsizei indexCount { 0 };
	};

	GpuMesh upload(const sqmath::SurfaceMesh& mesh)
	{
		std::vector<GLfloat> interleaved;
		interleaved.reserve(6 * mesh.vertices.size());
		for (size_t k = 0; k < mesh.vertices.size(); ++k)
			for (const auto* v : { &mesh.vertices[k], &mesh.normals[k] })
				interleaved.insert(interleaved.end(), { GLfloat((*v)[0]), GLfloat((*v)[1]), GLfloat((*v)[2]) });
		std::vector<GLuint> indices;
		indices.reserve(3 * mesh.triangles.size());
		for (const auto& t : mesh.triangles)
			indices.insert(indices.end(), { GLuint(t[0]), GLuint(t[1]), GLuint(t[2]) });
		GpuMesh gpu;
		glGenBuffers(1, &gpu.vertices);
		glBindBuffer(GL_ARRAY_BUFFER, gpu.vertices);
		glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(interleaved.size() * sizeof(GLfloat)), interleaved.data(), GL_STATIC_DRAW);
		glGenBuffers(1, &gpu.indices);
		glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gpu.indices);
		glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices.size() * sizeof(GLuint)), indices.data(), GL_STATIC_DRAW);
		glBindBuffer(GL_ARRAY_BUFFER, 0);
		glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
		gpu.indexCount = GLsizei(indices.size());
		return gpu;
	}

	void draw(const GpuMesh& gpu)
	{
		constexpr GLsizei stride = 6 * sizeof(GLfloat);
		glBindBuffer(GL_ARRAY_BUFFER, gpu.vertices);
		glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gpu.indices);
		glEnableClientState(GL_VERTEX_ARRAY);
		glEnableClientState(GL_NORMAL_ARRAY);
		glVertexPointer(3, GL_FLOAT, stride, nullptr);
		glNormalPointer(GL_FLOAT, stride, reinterpret_cast<const void*>(3 * sizeof(GLfloat)));
		glDrawElements(GL_TRIANGLES, gpu.indexCount, GL_UNSIGNED_INT, nullptr);
		glDisableClientState(GL_NORMAL_ARRAY);
		glDisableClientState(GL_VERTEX_ARRAY);
		glBindBuffer(GL_ARRAY_BUFFER, 0);
		glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
	}

	// Buffers per shape, quality and GL context, uploaded once: a frame only binds and draws them, each shared vertex
	// shaded once (client-side arrays were copied to the driver on every call; display lists unroll the indices).
	// Drawing happens on the GUI thread; the lock only guards against a second caller.
	class MeshBuffers {
	public:
		const GpuMesh& meshOf(const sqmath::ShapeParams& p, int subdivisions)
		{
			const std::lock_guard<std::mutex> lock(mutex);
			const auto                        key = std::make_pair(
                                glXGetCurrentContext(),
                                MeshKey { p.halfLengths[0],
                                          p.halfLengths[1],
                                          p.halfLengths[2],
                                          p.negativeHalfLengths[0],
                                          p.negativeHalfLengths[1],
                                          p.negativeHalfLengths[2],
                                          p.s1,
                                          p.s2,
                                          subdivisions });
			auto found = meshes.find(key);
			if (found != meshes.end() && glIsBuffer(found->second.vertices)) return found->second; // a closed view's buffers are gone
			if (meshes.size() >= maxMeshes) clear();                                               // a polydisperse scene: bounded memory
			return meshes[key] = upload(sqmath::surfaceMesh(p, subdivisions));
		}

	private:
		void clear()
		{
			for (const auto& [key, gpu] : meshes)
				if (key.first == glXGetCurrentContext()) {
					glDeleteBuffers(1, &gpu.vertices);
					glDeleteBuffers(1, &gpu.indices);
				}
			meshes.clear();
		}

		static constexpr size_t                           maxMeshes = 20000;
		std::mutex                                        mutex;
		std::map<std::pair<GLXContext, MeshKey>, GpuMesh> meshes;
	};

	MeshBuffers meshBuffers;

	// The quality attribute within the mesh's range; an out-of-range value is reported once per value.
	int usableQuality(int requested)
	{
		const int  usable   = std::clamp(requested, 1, sqmath::maxMeshSubdivisions);
		static int reported = usable;
		if (usable != requested && reported != requested) {
			std::cerr << "Gl1_Superellipsoid.quality = " << requested << " is outside [1, " << sqmath::maxMeshSubdivisions << "]: drawing with "
			          << usable << std::endl;
			reported = requested;
		}
		return usable;
	}

} // namespace

void Gl1_Superellipsoid::go(const shared_ptr<Shape>& shape, const shared_ptr<State>&, bool wireFrame, const GLViewInfo&)
{
	const auto& particle = static_cast<const Superellipsoid&>(*shape);
	glColor3v(particle.color);
	const GpuMesh& mesh = meshBuffers.meshOf(particle.params(), usableQuality(quality));
	glPushMatrix();
	if (particle.hasShapeFrame()) { // the mesh is in the shape's frame, the view in the body's
		const AngleAxisr frame(particle.shapeFrame());
		glRotatef(GLfloat(frame.angle() * 180 / M_PI), GLfloat(frame.axis()[0]), GLfloat(frame.axis()[1]), GLfloat(frame.axis()[2]));
	}
	if (wireFrame || wire) {
		glPushAttrib(GL_ENABLE_BIT | GL_POLYGON_BIT);
		glDisable(GL_LIGHTING); // lines in the plain colour
		glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
		draw(mesh);
		glPopAttrib();
	} else
		draw(mesh);
	glPopMatrix();
}

} // namespace yade
