// Omega (the running YADE instance) and ClassFactory, as laid out in libyade.so.
#pragma once
#include "Declare.hpp"
#include <list>

namespace yade {

class Scene;
class Factorable;

class Omega : public Singleton<Omega> {
public:
    hmsph::abi::Opaque<16> simulationLoop;                  // 0: shared_ptr<ThreadRunner>
    hmsph::abi::Opaque<16> simulationFlow_;                 // 16
    hmsph::abi::Opaque<48> dynlibs;                         // 32: std::map of class descriptors
    std::vector<shared_ptr<Scene>> scenes;                  // 80
    int currentSceneNb;                                     // 104
    shared_ptr<Scene> sceneAnother;                         // 112
    hmsph::abi::Opaque<8> startupLocalTime;                 // 128
    std::map<std::string, std::string> memSavedSimulations; // 136
    std::mutex tmpFileCounterMutex;                         // 184
    long tmpFileCounter;                                    // 224
    std::string tmpFileDir;                                 // 232
    std::string gdbCrashBatch;                              // 264
    char** origArgv;                                        // 296
    int origArgc;                                           // 304
    std::mutex renderMutex;                                 // 312
    std::string sceneFile;                                  // 352
    std::string confDir;                                    // 384

    const shared_ptr<Scene>& getScene() const; // libyade: the current scene (O in Python)
};

class ClassFactory : public Singleton<ClassFactory> {
public:
    using CreateFn = Factorable* (*)();
    using CreateSharedFn = shared_ptr<Factorable> (*)();
    using CreatePureCustomFn = void* (*)();

    hmsph::abi::Opaque<88> dlm;           // 8: DynLibManager
    hmsph::abi::Opaque<48> map;           // 96: std::map from class name to creators
    std::list<std::string> pluginClasses; // 144: classes Omega registers in yade.wrapper at start-up

    // Makes the class constructible by name (libyade).
    bool registerFactorable(std::string name, CreateFn create, CreateSharedFn createShared,
                            CreatePureCustomFn createPureCustom);
    // Adds class names to pluginClasses; fileAndClasses is {file, name..., nullptr} (libyade).
    void registerPluginClasses(const char* fileAndClasses[]);
    shared_ptr<Factorable> createShared(std::string name);

    virtual ~ClassFactory();
    virtual std::string getClassName() const;
    virtual std::string getBaseClassName(int) const;
};

} // namespace yade
